description: "pow(texel, 1/2.2) on the diffuse map: the colour is turned back into its sRGB encoding, as if GL had not decoded it (the decode missing)"
expect: fail
family: texture
hint: "looks like the diffuse colours are used sRGB-encoded (too light, washed out): GL decodes sRGB textures to linear, use texture() as it is with no pow()"
