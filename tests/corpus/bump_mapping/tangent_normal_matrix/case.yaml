description: "the tangent moved to eye space by the normal matrix (inverse transpose) instead of the model-view"
expect: fail
family: space
hint: "looks like the tangent was moved to eye space by the normal matrix: a tangent lies in the surface, use mat3(model_view)"
