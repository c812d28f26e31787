description: "two-sided lighting: for each light, n flipped to face it, so the side away from a light is lit like the lit one"
expect: fail
family: model
hint: "looks like the normal is flipped towards each light (two-sided lighting): the side away from a light must get only its ambient term"
