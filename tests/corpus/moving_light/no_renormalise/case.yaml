description: "interpolated normal used without normalize()"
expect: fail
family: normalisation
hint: "looks like the interpolated normal is not re-normalised in the fragment shader"
