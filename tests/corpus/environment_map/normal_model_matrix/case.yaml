description: "the normal moved to world space by the model matrix instead of its inverse transpose"
expect: fail
family: space
hint: "looks like the normal was transformed by the model matrix itself: use its inverse transpose"
