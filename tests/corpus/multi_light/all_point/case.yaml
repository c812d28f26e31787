description: "w ignored: every light treated as a point light"
expect: fail
family: light_kind
hint: "looks like directional lights (w = 0) are treated as point lights: for w = 0, l is the direction itself"
