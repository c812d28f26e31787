description: "v = normalize(epos): points from the eye to the fragment"
expect: fail
family: space
hint: "looks like the specular highlight is missing: add Ks * Is * max(n·h, 0)^shininess, with h = normalize(l + v) and v = normalize(-epos) pointing from the fragment to the eye"
