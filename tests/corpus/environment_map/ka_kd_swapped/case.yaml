description: "Ka and Kd swapped"
expect: fail
family: material
hint: "looks like Ka and Kd are swapped: ambient is Ka·Ia, diffuse is Kd·Id"
