description: "one expression for both light kinds, l = normalize(lpos.xyz - lpos.w * epos), terms reordered"
expect: pass
