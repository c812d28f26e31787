description: l = normalize(uPointLightingLocation), the point light taken as a direction
expect: fail
family: space
hint: "looks like the point light was used as a direction: l = normalize(uPointLightingLocation - position)"
