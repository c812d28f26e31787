description: "the specular term coloured with Kd instead of Ks"
expect: fail
family: material
hint: "looks like the highlight has the surface's colour: the specular term uses Kd instead of Ks"
