description: "the basis and the lighting in world space, the eye position from inverse(view_matrix)"
expect: pass
