description: "no specular term: ambient and diffuse only"
expect: fail
family: model
hint: "looks like the specular term is missing: add Ks * Is * max(r·v, 0)^shininess with r = reflect(-l, n)"
