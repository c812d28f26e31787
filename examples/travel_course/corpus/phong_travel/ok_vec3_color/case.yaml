description: "the colour read as in vec3 color (its alpha dropped), the lighting in one expression"
expect: pass
