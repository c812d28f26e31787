description: "one formula for both light kinds: l = normalize(lpos.xyz - lpos.w * epos)"
expect: pass
