description: "the reflected ray computed in the vertex shader and interpolated"
expect: fail
family: reflection
hint: "looks like the reflected ray was computed per vertex and interpolated: compute r = reflect(-v, n) in the fragment shader"
