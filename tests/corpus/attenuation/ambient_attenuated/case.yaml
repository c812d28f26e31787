description: "the ambient term multiplied by the attenuation too"
expect: fail
family: attenuation
hint: "looks like the ambient term was attenuated or cut off by the cone: add Ka·Ia[i] as it is, and multiply only the diffuse and specular terms by att and the spot factor"
