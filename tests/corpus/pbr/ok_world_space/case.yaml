description: "shading in world space, the eye from inverse(view_matrix)[3], normals by the inverse transpose of the model matrix"
expect: pass
