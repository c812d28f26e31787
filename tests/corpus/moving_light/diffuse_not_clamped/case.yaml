description: "diffuse term not clamped: when the light is behind the surface, negative n·l darkens the ambient"
expect: fail
family: model
hint: "looks like the diffuse term is not clamped at 0: when the light is behind the surface, n·l < 0 darkens the ambient"
