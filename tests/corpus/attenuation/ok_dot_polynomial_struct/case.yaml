description: "a Light struct and a while loop; att = 1 / dot(attenuation, (1, d, d²)), l by inversesqrt, the cone by step()"
expect: pass
