description: "the light position hard-coded in the shader (the first frame's of orbit_rotated_camera): the light never moves"
expect: fail
family: animation
hint: "looks like the light stays where it was in the first frame: read light_position, which the host moves every frame, instead of a position written in the shader"
