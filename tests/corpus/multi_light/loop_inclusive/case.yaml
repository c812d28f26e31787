description: "i <= num_lights: one light too many"
expect: fail
family: accumulation
hint: "looks like the loop runs one light too far (i <= num_lights): use i < num_lights"
