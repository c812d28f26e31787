description: "the interpolated normal not re-normalised before the basis is built"
expect: fail
family: normalisation
hint: "looks like the interpolated normal is not re-normalised in the fragment shader: interpolation shortens it"
