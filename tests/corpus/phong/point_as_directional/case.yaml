description: "w ignored: every light treated as a direction"
expect: fail
family: light_kind
hint: "looks like a point light (w = 1) was treated as a direction: l must point from the fragment to the light's position"
