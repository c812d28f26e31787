description: "no Reinhard tone map: the sum clipped by the screen"
expect: fail
family: tone_map
hint: "looks like the tone map is missing: map c to c / (1 + c) before the gamma encoding"
