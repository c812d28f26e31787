description: "light_position multiplied by inverse(view_matrix) instead of view_matrix"
expect: fail
family: space
hint: "looks like the light was moved by the inverse of the view matrix: world to eye space is view_matrix itself"
