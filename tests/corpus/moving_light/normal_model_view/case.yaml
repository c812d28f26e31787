description: "normals transformed by mat3(model_view) instead of its inverse transpose"
expect: fail
family: space
hint: "looks like normals are transformed by the model-view matrix itself: use the inverse transpose (normal matrix)"
