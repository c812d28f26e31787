description: "plain Blinn-Phong diffuse, no bands"
expect: fail
family: quantisation
hint: "looks like the diffuse term is not quantised into bands"
