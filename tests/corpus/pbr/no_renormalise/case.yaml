description: "the interpolated normal not re-normalised per fragment"
expect: fail
family: normalisation
hint: "looks like the interpolated normal was not re-normalised: normalize() it in the fragment shader"
