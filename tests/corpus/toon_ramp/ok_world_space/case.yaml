description: "world-space shading, the eye from inverse(view_matrix)[3], step() written as a comparison"
expect: pass
