description: "l points from the light to the fragment"
expect: fail
family: space
hint: "looks like l points from the light to the fragment: it must point from the fragment to the light"
