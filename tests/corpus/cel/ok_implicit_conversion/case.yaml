description: "cel_levels used as an int in float arithmetic (GLSL 3.30 converts it implicitly)"
expect: pass
