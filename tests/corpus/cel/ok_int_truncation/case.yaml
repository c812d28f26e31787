description: "bands by int() truncation (l·n >= 0, so it equals floor) and a ternary for step()"
expect: pass
