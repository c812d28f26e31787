description: "l = light - position (or the light's direction) used without normalize()"
expect: fail
family: normalisation
hint: "looks like l is not normalised: l·n then scales with the distance to the light and h = normalize(l + v) leans towards the light, so the lit side has the wrong brightness and the highlight moves; l = normalize(lpos.xyz - epos) for a point light, normalize(lpos.xyz) for a directional one"
