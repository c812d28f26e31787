description: "no specular term: ambient and diffuse only"
expect: fail
family: model
hint: "looks like the highlight spot is missing or too small: add Ks * Is * step(0.5, max(n·h, 0)^shininess) to the bands"
