description: "a tutorial's soft edge (smoothstep over the cone's last 5 degrees) instead of the hard one"
expect: fail
family: spotlight
hint: "looks like the cone's edge is soft: the handout's spotlight stops at spot_cutoff with a hard edge, (−l·s)^spot_exponent inside and 0 outside"
