description: "the shininess exponent halved (pow(n·h, shininess / 2))"
expect: fail
family: material
hint: "looks like the shininess exponent is off by a factor (the highlight is too wide): use shininess as given"
