description: "lightTravel used as l: the light comes from the side it travels to"
expect: fail
family: light_kind
hint: "looks like lightTravel was used as l: it is the way the light travels, so the vector towards the light is -lightTravel"
