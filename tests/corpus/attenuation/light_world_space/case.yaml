description: "light positions used as given, never multiplied by view_matrix"
expect: fail
family: space
hint: "looks like the lights were left in world space: bring light_position[i] to eye space with view_matrix"
