description: "r written out as 2(n·l)n - l, all in one expression: the same picture"
expect: pass
