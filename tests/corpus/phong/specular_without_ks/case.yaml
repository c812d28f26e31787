description: "the specular term is not multiplied by Ks"
expect: fail
family: material
hint: "looks like the specular term is missing its Ks factor"
