description: "the normal map texel used as it is, without remapping [0, 1] to [-1, 1]"
expect: fail
family: tangent_space
hint: "looks like the normal map's texel was used without remapping: n = texel·2 - 1 turns [0, 1] into [-1, 1]"
