description: "pow(abs(r·v), shininess): abs() silences the NaN of a negative base but lights the side away from the light"
expect: fail
family: model
hint: "looks like the specular base is abs(r·v): where r·v < 0 (the light behind the object, or far from the mirror direction) it lights a false highlight; clamp it, max(r·v, 0)"
