description: "r = reflect(l, n), the mirror of the wrong vector"
expect: fail
family: model
hint: "looks like reflect() got l instead of -l: r = reflect(-l, n) mirrors the incoming light"
