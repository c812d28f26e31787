description: "normal transformed by the model-view matrix, not its inverse transpose"
expect: fail
family: space
hint: "looks like the normal was transformed by the model-view matrix itself: use its inverse transpose"
