description: "the cone tested on the angle, degrees(acos(-l·s)) against spot_cutoff; ambient summed apart; the spot direction through the view matrix with w = 0"
expect: pass
