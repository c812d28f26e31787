description: "Ka and Kd swapped"
expect: fail
family: material
hint: "looks like Ka and Kd are swapped: ambient uses Ka, diffuse uses Kd"
