description: "cel_levels - 1 bands instead of cel_levels"
expect: fail
family: quantisation
hint: "looks like one band too few: the band count is cel_levels, floor(d·cel_levels) / cel_levels"
