description: "textureGrad() with dFdx/dFdy of uv: the same level of detail as texture()"
expect: pass
