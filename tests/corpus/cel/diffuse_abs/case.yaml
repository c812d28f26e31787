description: "bands of abs(l·n): the side away from the light gets bands as if it faced it"
expect: fail
family: model
hint: "looks like the bands are of abs(l·n): the side facing away from the light is banded; clamp it, floor(max(l·n, 0)·cel_levels)/cel_levels"
