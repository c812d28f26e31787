description: "texelFetch() of texel min(int(u·width), width - 1) on the middle row: the nearest texel by hand"
expect: pass
