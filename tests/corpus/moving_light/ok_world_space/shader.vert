#version 330 core
// World-space shading: position and normal handed on in world space.

in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 wpos;
out vec3 wnorm;

void main()
{
    vec4 w = model_matrix * vec4(position, 1.0);
    wpos = w.xyz;
    wnorm = transpose(inverse(mat3(model_matrix))) * normal;
    gl_Position = projection_matrix * view_matrix * w;
}
