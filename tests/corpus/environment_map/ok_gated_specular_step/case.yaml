description: "the accepted gated variant written with step(): specular times step(0, l·n)"
expect: pass
