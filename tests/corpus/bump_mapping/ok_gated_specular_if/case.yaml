description: "the accepted gated variant written with an if: the specular added only where n·l > 0"
expect: pass
