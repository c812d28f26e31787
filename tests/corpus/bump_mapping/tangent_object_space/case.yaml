description: "the tangent left in object space while N is in eye space"
expect: fail
family: space
hint: "looks like the tangent was left in object space: move it to eye space with mat3(model_view)"
