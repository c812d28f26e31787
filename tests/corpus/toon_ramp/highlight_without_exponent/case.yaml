description: "step(0.5, n·h): the shininess exponent forgotten in the highlight"
expect: fail
family: quantisation
hint: "looks like the highlight ignores shininess: step(0.5, max(n·h, 0)^shininess)"
