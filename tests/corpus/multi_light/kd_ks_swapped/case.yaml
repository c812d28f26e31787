description: "Kd and Ks swapped: the diffuse terms with Ks, the specular with Kd"
expect: fail
family: material
hint: "looks like Kd and Ks are swapped: the lit side has the highlights' colour and the highlights the surface's; diffuse is Kd·Id[i]·max(l·n, 0), specular Ks·Is[i]·max(n·h, 0)^shininess"
