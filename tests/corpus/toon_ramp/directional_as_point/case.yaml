description: "w ignored: every light treated as a point light at xyz"
expect: fail
family: light_kind
hint: "looks like a directional light (w = 0) was treated as a point light: for w = 0, l is the light's direction itself"
