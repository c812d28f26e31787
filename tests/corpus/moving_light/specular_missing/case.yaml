description: "the specular term left out"
expect: fail
family: model
hint: "looks like the specular highlight is missing: add Ks·Is·max(n·h, 0)^shininess"
