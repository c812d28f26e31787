description: "helper functions, inversesqrt, clamp for max and the basis written as a sum of its columns"
expect: pass
