description: "helper functions (one taking the sampler), inversesqrt(), clamp(l·n, 0, 1) for max()"
expect: pass
