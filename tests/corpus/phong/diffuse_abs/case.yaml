description: "abs(l·n) in the diffuse term: the side away from the light is lit as if it faced it"
expect: fail
family: model
hint: "looks like the diffuse term uses abs(l·n): the side facing away from the light is lit; clamp it, max(l·n, 0)"
