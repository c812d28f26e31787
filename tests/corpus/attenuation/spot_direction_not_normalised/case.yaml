description: "spot_direction rotated but not normalised"
expect: fail
family: normalisation
hint: "looks like spot_direction was not normalised: it is not unit length, so −l·s is not a cosine"
