description: "the ramp filtered linearly by hand (two texelFetch() lerped by the fraction) where the nearest texel is asked: the band edges are smeared"
expect: fail
family: texture
hint: "looks like the ramp is filtered (smooth band edges): take the nearest texel, texture() as bound already does"
