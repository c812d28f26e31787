description: v = (0, 0, 1) for every vertex, as if the eye were infinitely far away
expect: fail
family: model
hint: "looks like v is the same for every vertex: v = normalize(-p) points from the vertex to the eye at the origin"
