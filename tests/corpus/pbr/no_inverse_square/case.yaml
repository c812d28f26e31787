description: "a point light's radiance not divided by d²"
expect: fail
family: light_kind
hint: "looks like a point light does not fall off: its radiance is light_color / d², d the distance to the light"
