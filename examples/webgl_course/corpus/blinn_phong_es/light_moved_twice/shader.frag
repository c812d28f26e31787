#version 300 es
// Reference fragment shader (WebGL 2): Blinn-Phong with a point light given in eye space.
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
uniform highp mat4 u_view; // the vertex shader's precision: a uniform both stages declare must match

out vec4 o_color;

void main()
{
    vec3 n = normalize(v_normal);
    vec3 l = normalize((u_view * vec4(u_light.position, 1.0)).xyz - v_position);
    vec3 v = normalize(-v_position);
    vec3 h = normalize(l + v);
    vec3 color = u_light.ambient * u_ka
               + max(dot(l, n), 0.0) * u_light.diffuse * u_kd
               + pow(max(dot(n, h), 0.0), u_shininess) * u_light.specular * u_ks;
    o_color = vec4(color, 1.0);
}
