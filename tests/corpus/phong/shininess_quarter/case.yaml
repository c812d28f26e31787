description: "shininess divided by 4 (the Blinn-to-Phong conversion applied to the Phong exponent)"
expect: fail
family: material
hint: "looks like the shininess exponent is off by a factor (the highlight is too wide): use shininess as given"
