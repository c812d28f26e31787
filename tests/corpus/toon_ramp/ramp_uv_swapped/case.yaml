description: "the ramp read at (0.5, l·n): u and v swapped, a column of the ramp instead of its row"
expect: fail
family: texture
hint: "looks like the ramp coordinates are swapped: u = max(l·n, 0), v = 0.5"
