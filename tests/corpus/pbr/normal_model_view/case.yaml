description: "normals moved by mat3(model-view) instead of its inverse transpose"
expect: fail
family: space
hint: "looks like normals were moved by the model-view matrix: use its inverse transpose (the normal matrix)"
