description: "light_position multiplied by the model-view matrix, as if it moved with the object"
expect: fail
family: space
hint: "looks like the light was moved with the model: light_position is in world space, so only view_matrix applies"
