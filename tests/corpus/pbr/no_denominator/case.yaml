description: "the specular term without its 4·(n·l)·(n·v) denominator"
expect: fail
family: brdf
hint: "looks like the specular term lacks its denominator: D·G·F is divided by 4·(n·l)·(n·v)"
