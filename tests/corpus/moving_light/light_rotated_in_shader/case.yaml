description: "the shader moves the light itself (a quarter turn about y) on top of the host's move"
expect: fail
family: animation
hint: "looks like the shader moves the light itself: the host already uploads each frame's light_position; use it as given"
