description: "the accepted gated variant written with a float factor: specular times float(l·n > 0), r built by hand"
expect: pass
