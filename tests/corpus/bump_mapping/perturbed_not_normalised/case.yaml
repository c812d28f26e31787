description: "the perturbed normal mat3(T, B, N)·m not normalised (the filter shortens it)"
expect: fail
family: normalisation
hint: "looks like the perturbed normal is not normalised: filtering shortens the map's vectors, n = normalize(mat3(T, B, N) * m)"
