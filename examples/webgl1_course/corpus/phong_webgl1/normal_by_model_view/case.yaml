description: the normal transformed by uMVMatrix instead of uNMatrix
expect: fail
family: space
hint: "looks like the normal was transformed by the model-view matrix itself: use uNMatrix (its inverse transpose)"
