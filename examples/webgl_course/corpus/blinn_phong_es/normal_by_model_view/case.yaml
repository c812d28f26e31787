description: the normal transformed by mat3(u_view * u_model) instead of u_nmat
expect: fail
family: space
hint: "looks like the normal was transformed by the model-view matrix itself: use u_nmat (its inverse transpose)"
