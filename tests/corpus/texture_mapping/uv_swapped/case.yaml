description: "both maps sampled at (v, u)"
expect: fail
family: texture
hint: "looks like u and v are swapped: sample at uv, not uv.yx"
