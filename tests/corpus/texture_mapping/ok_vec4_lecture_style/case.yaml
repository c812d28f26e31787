description: "the lecture's vec4 arithmetic, texels kept as vec4, one normalize() for both light kinds"
expect: pass
