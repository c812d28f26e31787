description: "the accepted gated variant written with step(): the highlight times step(0, l·n)"
expect: pass
