description: "the interpolated normal used without normalize()"
expect: fail
family: normalisation
hint: "looks like the interpolated normal was not normalised in the fragment shader: it is shorter than 1 between the vertices"
