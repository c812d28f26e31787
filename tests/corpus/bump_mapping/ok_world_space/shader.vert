#version 330 core
in vec3 position;
in vec3 normal;
in vec2 texcoord;
in vec4 tangent;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 world_position;
out vec3 world_normal;
out vec3 world_tangent;
out float tangent_sign;
out vec2 tex;

void main()
{
    vec4 w = model_matrix * vec4(position, 1.0);
    world_position = w.xyz;
    world_normal = inverse(transpose(mat3(model_matrix))) * normal;
    world_tangent = mat3(model_matrix) * tangent.xyz;
    tangent_sign = tangent.w;
    tex = texcoord;
    gl_Position = projection_matrix * view_matrix * w;
}
