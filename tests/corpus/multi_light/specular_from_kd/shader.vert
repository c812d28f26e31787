#version 330 core
// Reference vertex shader: eye-space position and normal for per-fragment lighting.

in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 epos;  // eye-space position of the vertex
out vec3 enorm; // eye-space normal (not unit length after interpolation)

void main()
{
    mat4 model_view = view_matrix * model_matrix;
    vec4 p = model_view * vec4(position, 1.0);
    epos = p.xyz;
    // the inverse transpose keeps normals perpendicular under non-uniform scaling
    enorm = transpose(inverse(mat3(model_view))) * normal;
    gl_Position = projection_matrix * p;
}
