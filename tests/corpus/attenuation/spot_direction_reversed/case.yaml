description: "the cone test uses l·s (towards the light) instead of -l·s"
expect: fail
family: spotlight
hint: "looks like no fragment is inside the spotlight's cone: compare −l·s (l from the fragment to the light, s the spot direction) with cos(radians(spot_cutoff[i])): spot_cutoff is in degrees"
