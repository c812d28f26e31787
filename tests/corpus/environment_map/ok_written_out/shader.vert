#version 330 core
in vec3 position;
in vec3 normal;

uniform mat4 model_matrix;
uniform mat4 view_matrix;
uniform mat4 projection_matrix;

out vec3 world_pos;
out vec3 world_normal;

void main()
{
    world_pos = vec3(model_matrix * vec4(position, 1.0));
    world_normal = inverse(transpose(mat3(model_matrix))) * normal;
    gl_Position = projection_matrix * (view_matrix * vec4(world_pos, 1.0));
}
