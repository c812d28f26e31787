description: "v = -epos used without normalize()"
expect: fail
family: normalisation
hint: "looks like v is not normalised: r·v then scales with the distance to the eye, so the highlight has the wrong size and brightness; v = normalize(-epos)"
