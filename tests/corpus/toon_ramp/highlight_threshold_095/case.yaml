description: "step(0.95, ...) from a tutorial instead of step(0.5, ...): the highlight spot too small"
expect: fail
family: quantisation
hint: "looks like the highlight spot is missing or too small: step(0.5, max(n·h, 0)^shininess)"
