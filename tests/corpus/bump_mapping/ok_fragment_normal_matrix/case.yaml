description: "object-space inputs passed on; the normal matrix and the basis built in the fragment shader, with a struct"
expect: pass
