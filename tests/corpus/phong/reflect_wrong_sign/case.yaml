description: "r = reflect(l, n): the mirror of the wrong vector"
expect: fail
family: space
hint: "looks like the specular lobe is mirrored: r = reflect(-l, n) (reflect takes the incident direction) and v = normalize(-epos) must both point away from the surface"
