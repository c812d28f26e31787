description: "the Blinn-Phong specular lobe left smooth, not stepped"
expect: fail
family: model
hint: "looks like a smooth specular lobe: the toon highlight is a hard spot, step(0.5, max(n·h, 0)^shininess)"
