description: "integer division int(d·levels) / cel_levels: every band but the brightest becomes 0"
expect: fail
family: quantisation
hint: "looks like an integer division: int / int truncates, so almost every band is 0; divide as floats"
