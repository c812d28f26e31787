description: e = normalize(vPosition), pointing from the eye to the fragment
expect: fail
family: model
hint: "looks like e points from the eye to the fragment: e = normalize(-position) in eye space"
