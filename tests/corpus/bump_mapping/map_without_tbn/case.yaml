description: "the remapped texel used as the eye-space normal, without the TBN basis"
expect: fail
family: tangent_space
hint: "looks like the normal map's vector was used as the normal directly: it is in tangent space, carry it to eye space with mat3(T, B, N)"
