description: "w ignored: every light treated as a direction"
expect: fail
family: light_kind
hint: "looks like point lights (w = 1) are treated as directions: l must point from the fragment to the light"
