description: "each light's term not multiplied by n·l"
expect: fail
family: model
hint: "looks like the lights' terms are not multiplied by n·l (the cosine of the incoming light)"
