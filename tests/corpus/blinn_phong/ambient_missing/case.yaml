description: "the ambient term Ka·Ia left out of the sum"
expect: fail
family: material
hint: "looks like the ambient term Ka·Ia is missing: the side away from the light is black; add Ka·Ia to the sum"
