description: "the ramp colour used without Kd·Id"
expect: fail
family: material
hint: "looks like the ramp colour is missing its Kd * Id factor"
