description: "a fixed count of two lights"
expect: fail
family: accumulation
hint: "looks like a fixed number of lights: loop over num_lights"
