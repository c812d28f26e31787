description: "two-sided lighting: n flipped to face each light, so the side away from it is lit like the lit one"
expect: fail
family: model
hint: "looks like the normal is flipped towards each light (two-sided lighting): the side away from a light must get only its ambient term"
