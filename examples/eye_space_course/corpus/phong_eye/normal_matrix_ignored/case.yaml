description: the normal transformed by mat3(modelview) instead of normal_matrix
expect: fail
family: space
hint: "looks like the normal was transformed by the model-view matrix itself: use normal_matrix"
