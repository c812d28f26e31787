description: "highp precision, the half vector built from l and v written out: the same picture"
expect: pass
