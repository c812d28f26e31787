description: "abs(l·n) in each light's diffuse term: the side away from a light is lit as if it faced it"
expect: fail
family: model
hint: "looks like the diffuse term uses abs(l·n): the side facing away from a light is lit by it; clamp it, max(l·n, 0)"
