description: "v = normalize(epos): points from the eye to the fragment"
expect: fail
family: space
hint: "looks like v points from the eye to the fragment: in eye space v = normalize(-epos)"
