description: "the lecture's words taken literally: 1 / d², the coefficients ignored"
expect: fail
family: attenuation
hint: "looks like the attenuation is not 1 / (kc + kl·d + kq·d²): use all three coefficients of attenuation[i], with d and d²"
