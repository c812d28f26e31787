#version 330 core
in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 epos;
out vec3 enorm;

void main()
{
    mat4 model_view = view_matrix * model_matrix;
    vec4 p = model_view * vec4(position, 1.0);
    epos = p.xyz;
    enorm = transpose(inverse(mat3(model_view))) * normal;
    gl_Position = projection_matrix * p;
}
