#version 300 es
// Blinn-Phong (WebGL 2). It compiles and renders the ambient term only: add diffuse and specular.
precision mediump float;

struct Light {
    vec3 position; // eye space
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
};

in vec3 v_position;
in vec3 v_normal;

uniform Light u_light;
uniform vec3 u_ka, u_kd, u_ks;
uniform float u_shininess;

out vec4 o_color;

void main()
{
    vec3 color = u_light.ambient * u_ka;
    // TODO: diffuse max(l·n, 0)·u_light.diffuse·u_kd and specular pow(max(n·h, 0), u_shininess)·u_light.specular·u_ks
    o_color = vec4(color, 1.0);
}
