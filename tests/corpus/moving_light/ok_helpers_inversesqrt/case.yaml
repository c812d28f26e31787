description: "helper functions, inversesqrt instead of normalize, the normal matrix in the fragment shader"
expect: pass
