description: "both maps sampled at (u, 1 - v)"
expect: fail
family: texture
hint: "looks like v is flipped (1 - v): the grader already puts the image's top row at v = 1, so sample at uv as given"
