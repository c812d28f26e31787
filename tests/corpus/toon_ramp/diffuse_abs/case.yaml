description: "the ramp read at abs(l·n): the side away from the light shows the lit bands"
expect: fail
family: model
hint: "looks like the ramp is read at abs(l·n): the side facing away from the light shows the lit bands; read it at max(l·n, 0)"
