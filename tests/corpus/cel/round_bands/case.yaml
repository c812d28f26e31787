description: "round() instead of floor() for the diffuse bands"
expect: fail
family: quantisation
hint: "looks like the bands use round() (or ceil()) instead of floor(): floor(max(l·n, 0)·cel_levels) / cel_levels"
