description: "the attenuation computed per vertex and interpolated"
expect: fail
family: attenuation
hint: "looks like the attenuation was computed per vertex: compute d and att per fragment, in the fragment shader"
