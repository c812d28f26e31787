description: "world-space shading, eye from inverse(view_matrix)[3], one expression for both light kinds"
expect: pass
