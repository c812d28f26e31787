description: "the accepted gated variant written with an if: the highlight only where l·n > 0, the spot test as a comparison"
expect: pass
