description: "ambient Ka·Ia without the diffuse map: the unlit side is a flat colour"
expect: fail
family: texture
hint: "looks like the ambient term is not coloured by the diffuse map: ambient is Ka * Ia * D"
