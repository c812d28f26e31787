description: "the cosine -l·s compared with spot_cutoff in degrees"
expect: fail
family: spotlight
hint: "looks like no fragment is inside the spotlight's cone: compare −l·s (l from the fragment to the light, s the spot direction) with cos(radians(spot_cutoff[i])): spot_cutoff is in degrees"
