description: "the normal map read in the vertex shader and the result interpolated (one sample per vertex)"
expect: fail
family: texture
hint: "looks like the normal map was read per vertex: sample it in the fragment shader, at the interpolated texture coordinates"
