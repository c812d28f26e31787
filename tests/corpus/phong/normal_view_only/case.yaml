description: "normal transformed by the view matrix only: the model's rotation and scale are lost"
expect: fail
family: space
hint: "looks like the normal was transformed by the view matrix alone: use the inverse transpose of the model-view matrix"
