description: "the accepted gated variant written with step(): each light's specular times step(0, l·n)"
expect: pass
