description: "the direction of a directional light used without normalize()"
expect: fail
family: normalisation
hint: "looks like a directional light's direction is not normalised: l = normalize(light direction)"
