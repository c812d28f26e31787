description: "shading in eye space, the reflected ray moved back to world space with the view rotation's transpose"
expect: pass
