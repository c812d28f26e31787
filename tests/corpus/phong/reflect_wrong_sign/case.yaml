description: "r = reflect(l, n): the mirror of the wrong vector"
expect: fail
family: space
hint: "looks like r = reflect(l, n): reflect() expects the incident direction, r = reflect(-l, n)"
