description: "the diffuse term not scaled by kd = (1 − F)·(1 − metallic)"
expect: fail
family: brdf
hint: "looks like the diffuse term is not scaled by kd = (1 − F)·(1 − metallic): a metal has no diffuse term"
