description: "no highlight: ambient and the ramp only"
expect: fail
family: model
hint: "looks like the highlight spot is missing or too small: step(0.5, max(n·h, 0)^shininess)"
