description: "texture() at u = l·n without max(): the ramp is bound with clamp to edge, so u < 0 reads the first texel exactly as u = 0 does"
expect: pass
