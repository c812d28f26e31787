description: "half a texel added to uv (a Direct3D 9 habit): texel centres are already at half-integers in GL"
expect: fail
family: texture
hint: "looks like the texture coordinates were scaled or offset: sample at uv exactly as the vertex shader passes it on"
