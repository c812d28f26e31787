description: "the cone without its fall-off: spot factor 1 inside"
expect: fail
family: spotlight
hint: "looks like the spot exponent is missing: inside the cone the spot factor is (−l·s)^spot_exponent[i], not 1"
