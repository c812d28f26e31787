description: "refract() instead of reflect()"
expect: fail
family: reflection
hint: "looks like the ray was refracted, not reflected: a mirror reflection is reflect(-v, n)"
