#version 330 core
// A vertex shader for the lecture's fragment shader (the lecture shows only the fragment
// stage): eye-space position as vec4 epos and the eye-space normal as norm.

in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec4 epos;
out vec3 norm;

void main()
{
    mat4 model_view = view_matrix * model_matrix;
    epos = model_view * vec4(position, 1.0);
    norm = transpose(inverse(mat3(model_view))) * normal;
    gl_Position = projection_matrix * epos;
}
