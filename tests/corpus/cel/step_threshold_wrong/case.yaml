description: "step(0.95, ...): a tutorial's highlight threshold instead of the assignment's 0.5"
expect: fail
family: quantisation
hint: "looks like the highlight spot is missing or too small: add Ks * Is * step(0.5, max(n·h, 0)^shininess) to the bands"
