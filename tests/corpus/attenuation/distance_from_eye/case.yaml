description: "d measured from the eye (length(epos)) instead of from the light"
expect: fail
family: attenuation
hint: "looks like d is the distance from the eye: it is the distance from the fragment to the light, length(light − p)"
