description: "texelFetch() at int(l·n · width) with l·n not clamped: on the unlit side the index is negative, an out-of-range fetch (undefined; llvmpipe returns 0)"
expect: fail
family: texture
hint: "looks like the ramp lookup leaves the texture on the unlit side: clamp l·n to [0, 1] (max(l·n, 0)) before you index the ramp"
