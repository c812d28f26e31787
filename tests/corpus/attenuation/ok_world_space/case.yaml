description: "world space throughout: the eye position from inverse(view_matrix)[3], Horner's form of the polynomial"
expect: pass
