#version 330 core
in vec3 a_position;
in vec3 a_normal;
uniform mat4 u_model, u_view, u_projection;
out vec3 v_position; // world space
out vec3 v_normal;   // world space
void main()
{
    vec4 world = u_model * vec4(a_position, 1.0);
    v_position = world.xyz;
    v_normal = mat3(transpose(inverse(u_model))) * a_normal;
    gl_Position = u_projection * u_view * world;
}
