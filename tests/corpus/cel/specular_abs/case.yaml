description: "step(0.5, pow(abs(n·h), shininess)): abs() silences the NaN of a negative base but puts a spot on the unlit side when the light is behind"
expect: fail
family: model
hint: "looks like the highlight's base is abs(n·h): where n·h < 0 (the light behind the object) a false spot appears on the unlit side; clamp it, max(n·h, 0)"
