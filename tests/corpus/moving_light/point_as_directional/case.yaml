description: "the point light treated as a direction: l = normalize(light position), the same for every fragment"
expect: fail
family: light_kind
hint: "looks like the point light is treated as a direction: l must point from each fragment to the light, normalize(light - epos)"
