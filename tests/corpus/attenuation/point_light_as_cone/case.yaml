description: "spot_cutoff 180 not treated as a point light: its 'cone' runs the exponent on every fragment, pow() of a negative cosine behind it"
expect: fail
family: spotlight
hint: "looks like a point light (spot_cutoff 180) was treated as a cone: its spot factor is 1 in every direction"
