description: "the reflection written out as 2(n·v)n - v, the mix as (1 - k)·a + k·b, inversesqrt and helper functions"
expect: pass
