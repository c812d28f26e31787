description: "the ramp read from its far end: u = 1 - max(l·n, 0)"
expect: fail
family: quantisation
hint: "looks like the ramp is read backwards: u = max(l·n, 0), dark at u = 0"
