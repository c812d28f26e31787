description: "the cel assignment's bands, Kd·Id·floor(l·n·4)/4, instead of the ramp's colours"
expect: fail
family: quantisation
hint: "looks like the bands are computed with floor() instead of read from the ramp: R = texture(diffuse_ramp, vec2(max(l·n, 0), 0.5)).rgb"
