description: "the ramp read at v = 0: its bottom row, not the band colours of the middle row"
expect: fail
family: texture
hint: "looks like the ramp is read off its middle row: sample it at v = 0.5"
