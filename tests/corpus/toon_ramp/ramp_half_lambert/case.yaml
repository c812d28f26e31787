description: "the ramp indexed by the half-Lambert 0.5·l·n + 0.5 instead of max(l·n, 0)"
expect: fail
family: quantisation
hint: "looks like the ramp is indexed by a remapped l·n (such as 0.5·l·n + 0.5): use u = max(l·n, 0)"
