description: "no specular term: ambient and diffuse only"
expect: fail
family: model
hint: "looks like the specular highlight is missing: add Ks * Is * max(n·h, 0)^shininess, with h = normalize(l + v) and v = normalize(-epos) pointing from the fragment to the eye"
