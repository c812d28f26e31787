description: "the light left in world space"
expect: fail
family: space
hint: "looks like the light was left in world space: bring light_position to eye space with view_matrix"
