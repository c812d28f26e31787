description: "the diffuse band multiplied by Id only, Kd forgotten"
expect: fail
family: material
hint: "looks like the diffuse band is missing its Kd factor"
