description: "d from the world-space light position to the eye-space fragment"
expect: fail
family: space
hint: "looks like d mixes spaces: measure the distance between the light and the fragment in one space (both in eye space: view_matrix * light_position[i] and epos)"
