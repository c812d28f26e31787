description: "step(x, 0.5) instead of step(0.5, x): the highlight is inverted"
expect: fail
family: quantisation
hint: "looks like step()'s arguments are swapped: step(edge, x) is 1 where x >= edge, so the highlight is step(0.5, ...)"
