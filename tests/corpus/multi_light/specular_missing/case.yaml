description: "no specular term: ambient and diffuse only"
expect: fail
family: model
hint: "looks like the specular term is missing: add Ks * Is[i] * max(n·h, 0)^shininess for every light"
