description: "the tutorial's form: max() dots, 4·(n·v)·(n·l) + 0.0001 in the denominator, Schlick's powers multiplied out"
expect: pass
