description: "the tone-mapped colour written without the gamma encoding"
expect: fail
family: tone_map
hint: "looks like the gamma encoding is missing: after the tone map write pow(c, vec3(1.0 / 2.2))"
