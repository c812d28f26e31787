#version 330
// Reference vertex shader: the host gives modelview, projection and the normal matrix.

in vec3 vertex_position;
in vec3 vertex_normal;

uniform mat4 modelview;
uniform mat4 projection;
uniform mat3 normal_matrix;

out vec3 eye_position;
out vec3 eye_normal;

void main()
{
    vec4 p = modelview * vec4(vertex_position, 1.0);
    eye_position = p.xyz;
    eye_normal = normal_matrix * vertex_normal;
    gl_Position = projection * p;
}
