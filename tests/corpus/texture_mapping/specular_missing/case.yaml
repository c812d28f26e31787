description: "no specular term: the textured ambient and diffuse only"
expect: fail
family: model
hint: "looks like the specular highlight is missing: add Ks * S * Is * max(n·h, 0)^shininess, with h = normalize(l + v) and v = normalize(-epos)"
