description: "uv remapped to [-1, 1] with uv * 2 - 1 before sampling (a normal map's decode applied to coordinates)"
expect: fail
family: texture
hint: "looks like the texture coordinates were scaled or offset: sample at uv exactly as the vertex shader passes it on"
