#version 330 core
in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 object_position;
out vec3 object_normal;

void main()
{
    object_position = position;
    object_normal = normal;
    gl_Position = projection_matrix * view_matrix * model_matrix * vec4(position, 1.0);
}
