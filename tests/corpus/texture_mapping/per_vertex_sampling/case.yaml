description: "both maps sampled in the vertex shader and the colours interpolated (Gouraud-style lookup): detail finer than the mesh is lost"
expect: fail
family: texture
hint: "looks like the textures are sampled per vertex: sample them in the fragment shader with the interpolated uv"
