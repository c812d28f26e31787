#version 330 core
struct Light { vec4 position; vec3 color; };
in vec3 v_position;
in vec3 v_normal;
out vec4 frag_color;
uniform Light u_light;
uniform vec3 u_ambient, u_kd;
uniform mat4 u_view;
void main()
{
    vec4 light = inverse(u_view) * u_light.position; // eye space back to world space
    vec3 n = normalize(v_normal);
    vec3 l = normalize(light.w == 0.0 ? light.xyz : light.xyz - v_position);
    frag_color = vec4(u_kd * (u_ambient + u_light.color * max(dot(n, l), 0.0)), 1.0);
}
