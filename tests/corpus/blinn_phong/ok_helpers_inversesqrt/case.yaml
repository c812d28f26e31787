description: "helper functions, inversesqrt() and clamp() for max()"
expect: pass
