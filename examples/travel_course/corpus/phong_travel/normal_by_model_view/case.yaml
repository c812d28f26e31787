description: "the normal transformed by mat3(modelViewMatrix) instead of normalMatrix"
expect: fail
family: space
hint: "looks like the normal was transformed by the model-view matrix itself: use normalMatrix (its inverse transpose)"
