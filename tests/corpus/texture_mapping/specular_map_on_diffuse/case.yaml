description: "the specular map multiplies the diffuse term instead of the highlight"
expect: fail
family: texture
hint: "looks like the specular map scales the diffuse term: it belongs to the highlight only"
