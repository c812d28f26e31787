description: "helper functions, inversesqrt() and clamp() for max(), the reflection written out"
expect: pass
