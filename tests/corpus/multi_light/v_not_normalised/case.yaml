description: "v = -epos used without normalize()"
expect: fail
family: normalisation
hint: "looks like v is not normalised: h = normalize(l + v) is then no longer halfway between l and v, so the highlights move; v = normalize(-epos)"
