description: "light_position used as given, never multiplied by view_matrix"
expect: fail
family: space
hint: "looks like the light was left in world space: bring light_position to eye space with view_matrix"
