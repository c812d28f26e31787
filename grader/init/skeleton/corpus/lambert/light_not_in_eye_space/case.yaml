description: the eye-space light moved by the view matrix a second time
expect: fail
family: space
hint: "looks like the light was moved to eye space twice: u_light.position is already in eye space"
