description: "the half vector (Blinn-Phong) instead of the mirror direction r"
expect: fail
family: model
hint: "looks like Blinn-Phong (n·h) where this assignment asks for Phong (r·v, r = reflect(-l, n))"
