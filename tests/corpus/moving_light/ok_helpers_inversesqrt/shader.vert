#version 330 core
in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 epos;
out vec3 onorm; // object-space normal: the fragment shader applies the normal matrix

void main()
{
    vec4 p = view_matrix * (model_matrix * vec4(position, 1.0));
    epos = p.xyz;
    onorm = normal;
    gl_Position = projection_matrix * p;
}
