description: "the accepted gated variant written with mix() and step(): no highlight where l·n <= 0"
expect: pass
