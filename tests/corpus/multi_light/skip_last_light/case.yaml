description: "i < num_lights - 1: the last light is left out"
expect: fail
family: accumulation
hint: "looks like the last light is left out: loop while i < num_lights"
