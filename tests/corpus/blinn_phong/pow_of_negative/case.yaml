description: "pow(n·h, shininess) without max(): pow of a negative base is undefined (NaN on Mesa)"
expect: fail
family: model
hint: "looks like pow() gets a negative base where n·h < 0 (undefined in GLSL): clamp it, pow(max(n·h, 0), shininess)"
