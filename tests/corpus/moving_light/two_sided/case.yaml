description: "two-sided lighting: n flipped to face the light, so the side away from the light is lit while it is behind"
expect: fail
family: model
hint: "looks like the normal is flipped towards the light (two-sided lighting): the side away from the light must get only the ambient term"
