description: "#version 100 written out, highp, r = 2(n·l)n - l by hand: the same picture"
expect: pass
