description: "no light adds its ambient term Ka·Ia[i]"
expect: fail
family: material
hint: "looks like the ambient terms Ka·Ia[i] are missing: what no light reaches is black; every light adds Ka·Ia[i]"
