description: "l = light - position (or the light's direction) used without normalize()"
expect: fail
family: normalisation
hint: "looks like l is not normalised: l·n and r = reflect(-l, n) then scale with the distance to the light, so the lit side and the highlight have the wrong brightness; l = normalize(lpos.xyz - epos) for a point light, normalize(lpos.xyz) for a directional one"
