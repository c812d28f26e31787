description: "loop to MAX_LIGHTS instead of num_lights: the unused array entries are added too"
expect: fail
family: accumulation
hint: "looks like the loop runs to MAX_LIGHTS: only the first num_lights entries are lights"
