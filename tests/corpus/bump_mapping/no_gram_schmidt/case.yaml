description: "the interpolated tangent normalised but not made perpendicular to N again (Gram-Schmidt skipped)"
expect: fail
family: tangent_space
hint: "looks like the tangent was not made perpendicular to the normal again: T = normalize(t - N·dot(N, t)) per fragment"
