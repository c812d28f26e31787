description: "Phong's r·v lobe instead of Blinn-Phong's n·h"
expect: fail
family: model
hint: "looks like Phong's r·v lobe instead of Blinn-Phong's n·h"
