description: "h = normalize(L + v) with L = light - position not yet normalised"
expect: fail
family: normalisation
hint: "looks like the half vector was built from an unnormalised l: h = normalize(normalize(l) + normalize(v))"
