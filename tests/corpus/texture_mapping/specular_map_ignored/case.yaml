description: "the highlight is Ks·Is·max(n·h, 0)^s everywhere: the specular map is never applied"
expect: fail
family: texture
hint: "looks like the specular map is ignored: multiply the highlight by texture(specular_map, uv).rgb"
