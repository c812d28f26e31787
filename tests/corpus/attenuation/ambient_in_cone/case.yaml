description: "the whole light, ambient included, scaled by attenuation and spot (as OpenGL 2's fixed function did)"
expect: fail
family: spotlight
hint: "looks like the ambient term was attenuated or cut off by the cone: add Ka·Ia[i] as it is, and multiply only the diffuse and specular terms by att and the spot factor"
