description: "F0 = 0.04 for every material: a metal's reflection not tinted by its base colour"
expect: fail
family: brdf
hint: "looks like F0 is 0.04 everywhere: mix it with the base colour by metallic, F0 = mix(vec3(0.04), base_color, metallic)"
