description: "normal transformed by the model matrix only, left in world space"
expect: fail
family: space
hint: "looks like the normal was left in world space while the rest is in eye space: include view_matrix"
