description: "the loop runs to MAX_LIGHTS: the decoy entries past num_lights light the model"
expect: fail
family: accumulation
hint: "looks like the loop runs past num_lights: the entries after num_lights are not lights of this scene"
