#version 330 core
// Object-space inputs passed on untouched: the fragment shader does every transform.

in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 opos;
out vec3 onorm;

void main()
{
    opos = position;
    onorm = normal;
    gl_Position = projection_matrix * (view_matrix * (model_matrix * vec4(position, 1.0)));
}
