description: "cos() given the cutoff in degrees, without radians()"
expect: fail
family: spotlight
hint: "looks like the spotlight's cone has the wrong size: it lights only where −l·s ≥ cos(radians(spot_cutoff[i])) (spot_cutoff is in degrees, cos() takes radians) and nothing outside"
