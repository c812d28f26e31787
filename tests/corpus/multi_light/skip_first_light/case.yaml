description: "the loop starts at 1: light 0 is left out"
expect: fail
family: accumulation
hint: "looks like light 0 is left out: the loop starts at i = 0"
