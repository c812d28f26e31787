description: "two-sided lighting: n flipped to face the light, so the unlit side shows the bands and highlight of a lit one"
expect: fail
family: model
hint: "looks like the normal is flipped towards the light (two-sided lighting): the side away from the light must read the ramp's first texel and get no highlight"
