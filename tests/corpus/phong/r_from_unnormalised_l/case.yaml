description: "r = reflect(-L, n) with L = light - position not yet normalised"
expect: fail
family: normalisation
hint: "looks like r was reflected from an unnormalised l: normalise l before reflect()"
