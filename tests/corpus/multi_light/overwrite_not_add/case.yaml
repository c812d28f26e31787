description: "color = ... inside the loop: only the last light remains"
expect: fail
family: accumulation
hint: "looks like each light overwrites the colour instead of adding to it (= instead of +=)"
