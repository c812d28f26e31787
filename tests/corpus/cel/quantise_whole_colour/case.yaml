description: "the final colour quantised instead of the diffuse term"
expect: fail
family: quantisation
hint: "looks like the whole colour is quantised: only the diffuse term l·n is cut into bands"
