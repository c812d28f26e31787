description: "helper functions, inversesqrt(), clamp() and x - fract(x) for floor(x)"
expect: pass
