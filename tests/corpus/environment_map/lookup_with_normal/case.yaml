description: "the cube map looked up with the normal instead of the reflected ray"
expect: fail
family: reflection
hint: "looks like the cube map was looked up with the normal: look it up with the reflected ray r = reflect(-v, n)"
