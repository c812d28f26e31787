description: v = normalize(v_position), pointing from the eye to the fragment
expect: fail
family: model
hint: "looks like v points from the eye to the fragment: v = normalize(-position) in eye space"
