description: "G / (4 (n·l)(n·v)) cancelled into one visibility term, 1 / (4 (n·l(1 − k) + k)(n·v(1 − k) + k)), the tone map written with a divide per channel"
expect: pass
