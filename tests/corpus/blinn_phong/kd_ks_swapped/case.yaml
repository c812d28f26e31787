description: "Kd and Ks swapped: the diffuse term with Ks, the specular with Kd"
expect: fail
family: material
hint: "looks like Kd and Ks are swapped: the lit side has the highlight's colour and the highlight the surface's; diffuse is Kd·Id·max(l·n, 0), specular Ks·Is·max(n·h, 0)^shininess"
