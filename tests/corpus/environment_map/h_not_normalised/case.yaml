description: "the half vector not normalised"
expect: fail
family: normalisation
hint: "looks like the half vector is not normalised: h = normalize(l + v)"
