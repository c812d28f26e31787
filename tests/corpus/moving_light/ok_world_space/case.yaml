description: "shading in world space, the eye position from inverse(view_matrix)"
expect: pass
