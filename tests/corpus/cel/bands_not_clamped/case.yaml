description: "floor(l·n·levels) without max(): a negative band darkens the unlit side"
expect: fail
family: model
hint: "looks like l·n is not clamped at 0 before banding: the unlit side gets a negative band"
