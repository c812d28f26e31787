description: the normal moved by the model-view matrix itself, not by its inverse transpose
expect: fail
family: space
hint: "looks like the normal was transformed by the model-view matrix itself: under a non-uniform scale use its inverse transpose"
