description: "pow(texel, 2.2) on the diffuse map, which GL has already decoded from sRGB: the decode is doubled"
expect: fail
family: texture
hint: "looks like the diffuse colours were decoded from sRGB a second time (too dark, too saturated): GL already decodes sRGB textures, use texture() as it is"
