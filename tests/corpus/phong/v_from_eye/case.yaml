description: "v = normalize(epos): points from the eye to the fragment"
expect: fail
family: space
hint: "looks like the specular lobe is mirrored: r = reflect(-l, n) (reflect takes the incident direction) and v = normalize(-epos) must both point away from the surface"
