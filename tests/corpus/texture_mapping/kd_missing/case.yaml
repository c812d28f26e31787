description: "the diffuse map replaces Kd instead of multiplying it"
expect: fail
family: material
hint: "looks like Kd is missing from the diffuse term: it is Kd * D * (l·n) * Id"
