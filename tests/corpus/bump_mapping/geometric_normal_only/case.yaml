description: "the normal map ignored: lit with the interpolated geometric normal"
expect: fail
family: tangent_space
hint: "looks like the normal map is not used: the normal must come from the map, n = normalize(mat3(T, B, N) * m)"
