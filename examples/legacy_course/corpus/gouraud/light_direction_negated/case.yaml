description: l = -lightDirection, pointing away from the light
expect: fail
family: space
hint: "looks like l points away from the light: lightDirection already points from the surface to the light"
