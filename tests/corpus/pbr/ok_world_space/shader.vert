#version 330 core
// Reference vertex shader: eye-space position and normal for per-fragment lighting.

in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 wpos;  // world-space position of the vertex
out vec3 wnorm; // world-space normal

void main()
{
    vec4 w = model_matrix * vec4(position, 1.0);
    wpos = w.xyz;
    // the inverse transpose keeps normals perpendicular under non-uniform scaling
    wnorm = transpose(inverse(mat3(model_matrix))) * normal;
    gl_Position = projection_matrix * view_matrix * w;
}
