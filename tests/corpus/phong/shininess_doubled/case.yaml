description: "the shininess exponent doubled (pow(r·v, 2 * shininess))"
expect: fail
family: material
hint: "looks like the shininess exponent is off by a factor (the highlight is too small): use shininess as given"
