description: "the map's x carried along B and its y along T: mat3(B, T, N)"
expect: fail
family: tangent_space
hint: "looks like T and B are swapped: the map's x (red) goes along T (+u), its y (green) along B (+v)"
