description: "r' = reflect(l, n) = -r compared with -v"
expect: pass
