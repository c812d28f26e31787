description: "r written out as 2(n·l)n - l: the same picture"
expect: pass
