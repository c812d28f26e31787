description: "the eye position from inverse(view_matrix)[3] and reflect() of the incident ray normalize(p - eye)"
expect: pass
