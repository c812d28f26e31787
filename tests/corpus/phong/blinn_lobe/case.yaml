description: "Blinn-Phong's n·h lobe instead of Phong's r·v"
expect: fail
family: model
hint: "looks like Blinn-Phong's n·h lobe instead of Phong's r·v"
