description: "l pointing from the light to the surface"
expect: fail
family: space
hint: "looks like l points from the light to the surface: it must point from the surface to the light"
