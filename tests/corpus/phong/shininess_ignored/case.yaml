description: "the shininess exponent left out: max(r·v, 0) without pow()"
expect: fail
family: material
hint: "looks like the shininess exponent is missing: the highlight spreads over the whole lit side; use pow(max(r·v, 0), shininess)"
