#version 330 core
// Correct variant: shading in world space; the normal matrix of the model matrix alone.

in vec3 position;
in vec3 normal;
in vec2 texcoord;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 wpos;
out vec3 wnorm;
out vec2 st;

void main()
{
    vec4 w = model_matrix * vec4(position, 1.0);
    wpos = w.xyz;
    wnorm = transpose(inverse(mat3(model_matrix))) * normal;
    st = texcoord;
    gl_Position = projection_matrix * view_matrix * w;
}
