description: "the diffuse term uses the ambient intensity Ia instead of Id"
expect: fail
family: material
hint: "looks like the diffuse term uses Ia instead of Id"
