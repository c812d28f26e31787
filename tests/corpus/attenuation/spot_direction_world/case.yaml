description: "spot_direction used in world space against an eye-space l"
expect: fail
family: space
hint: "looks like spot_direction was left in world space: rotate it to eye space with mat3(view_matrix), like the light"
