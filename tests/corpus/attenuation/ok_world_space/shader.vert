#version 330 core
// Lighting in world space: position and normal by the model matrix only.

in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 wpos;
out vec3 wnorm;

void main()
{
    vec4 p = model_matrix * vec4(position, 1.0);
    wpos = p.xyz;
    wnorm = transpose(inverse(mat3(model_matrix))) * normal;
    gl_Position = projection_matrix * view_matrix * p;
}
