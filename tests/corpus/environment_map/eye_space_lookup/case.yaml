description: "shading in eye space (as the lecture does) and the cube map looked up with the eye-space reflected ray"
expect: fail
family: space
hint: "looks like the cube map was looked up with an eye-space direction: the cube map is in world space, move r back with transpose(mat3(view_matrix)) (or shade in world space)"
