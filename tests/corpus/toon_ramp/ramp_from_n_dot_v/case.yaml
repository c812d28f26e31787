description: "the ramp indexed by n·v (a view-dependent rim ramp) instead of l·n"
expect: fail
family: quantisation
hint: "looks like the ramp is indexed by n·v: the band comes from the light, u = max(l·n, 0)"
