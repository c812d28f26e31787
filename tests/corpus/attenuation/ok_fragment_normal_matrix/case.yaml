description: "object-space inputs, the normal matrix in the fragment shader, degrees to radians by hand, d² by pow(d, 2), a constant-bound loop with break and continue"
expect: pass
