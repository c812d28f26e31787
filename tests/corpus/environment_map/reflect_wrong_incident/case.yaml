description: "reflect() given v (fragment to eye) instead of the incident ray -v"
expect: fail
family: reflection
hint: "looks like reflect() got the wrong incident vector: it mirrors the ray from the eye to the fragment, reflect(-v, n) with v = normalize(camera_position - wpos)"
