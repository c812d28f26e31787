description: "shininess multiplied by 4 (the Phong-to-Blinn conversion applied to the Blinn-Phong exponent)"
expect: fail
family: material
hint: "looks like the shininess exponent is off by a factor (the highlight is too small): use shininess as given"
