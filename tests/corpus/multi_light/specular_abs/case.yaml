description: "pow(abs(n·h), shininess) per light: abs() silences the NaN of a negative base but lights the rim when a light is behind"
expect: fail
family: model
hint: "looks like the specular base is abs(n·h): where n·h < 0 (a light behind the object) it lights a false highlight on the rim; clamp it, max(n·h, 0)"
