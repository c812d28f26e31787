description: "the light position left in world space (not moved by view_matrix)"
expect: fail
family: space
hint: "looks like the light is in world space: move light_position to eye space with view_matrix, as epos and n are"
