description: "Lambert's diffuse base_color without the division by π"
expect: fail
family: brdf
hint: "looks like the diffuse term is base_color instead of base_color / π (Lambert's BRDF)"
