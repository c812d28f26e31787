description: "the ramp colour multiplied by max(l·n, 0) again: smooth shading inside every band"
expect: fail
family: model
hint: "looks like the ramp colour is multiplied by l·n again: the ramp replaces the Lambert factor"
