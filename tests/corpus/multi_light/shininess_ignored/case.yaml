description: "the shininess exponent left out: max(n·h, 0) without pow()"
expect: fail
family: material
hint: "looks like the shininess exponent is missing: the highlights spread over the whole lit side; use pow(max(n·h, 0), shininess)"
