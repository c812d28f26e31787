#version 330 core
// Reference fragment shader: ambient + Lambert diffuse, per fragment, in eye space.

struct Light {
    vec4 position; // eye space; w = 0 directional
    vec3 color;
};

in vec3 v_position;
in vec3 v_normal;

out vec4 frag_color;

uniform Light u_light;
uniform vec3 u_ambient;
uniform vec3 u_kd;

void main()
{
    vec3 n = normalize(v_normal);
    vec3 l = u_light.position.w == 0.0 ? normalize(u_light.position.xyz)
                                       : normalize(u_light.position.xyz - v_position);
    vec3 color = u_ambient * u_kd + max(dot(l, n), 0.0) * u_light.color * u_kd;
    frag_color = vec4(color, 1.0);
}
