description: "diffuse term not clamped: negative n·l darkens the unlit side"
expect: fail
family: model
hint: "looks like the diffuse term is not clamped at 0: where n·l < 0 it darkens the ambient"
