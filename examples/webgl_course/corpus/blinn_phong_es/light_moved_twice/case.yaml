description: the eye-space light position multiplied by the view matrix again
expect: fail
family: space
hint: "looks like the light was moved to eye space twice: u_light.position is already in eye space"
