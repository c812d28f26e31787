description: "the interpolated normal not re-normalised (reflect() and the highlight need a unit normal)"
expect: fail
family: normalisation
hint: "looks like the interpolated normal is not re-normalised in the fragment shader: interpolation shortens it, and reflect() needs a unit normal"
