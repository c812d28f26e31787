#version 330 core
in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec4 p_world;
out vec3 n_world;

void main()
{
    p_world = model_matrix * vec4(position, 1.0);
    n_world = transpose(inverse(mat3(model_matrix))) * normal;
    gl_Position = projection_matrix * view_matrix * p_world;
}
