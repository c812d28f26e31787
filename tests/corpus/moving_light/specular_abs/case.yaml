description: "pow(abs(n·h), shininess): abs() silences the NaN of a negative base but lights the rim while the light is behind"
expect: fail
family: model
hint: "looks like the specular base is abs(n·h): while the light is behind the object it lights a false highlight on the rim; clamp it, max(n·h, 0)"
