#version 330 core
// Diffuse (Lambert) shading. It compiles and renders the ambient term only: add the diffuse term.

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
    vec3 color = u_ambient * u_kd;
    // TODO: add max(l·n, 0) · u_light.color · u_kd, with n = normalize(v_normal) and l pointing to the light
    frag_color = vec4(color, 1.0);
}
