description: "the vertex colour ignored: a white albedo"
expect: fail
family: material
hint: "looks like the vertex colour was not used: the albedo is the colour each vertex carries (the color input)"
