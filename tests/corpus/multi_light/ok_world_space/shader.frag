#version 330 core
// Several lights, shaded in world space.
#define MAX_LIGHTS 8

in vec3 wpos;
in vec3 wnorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS], Ia[MAX_LIGHTS], Id[MAX_LIGHTS], Is[MAX_LIGHTS];
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

void main()
{
    vec3 eye = inverse(view_matrix)[3].xyz;
    vec3 n = normalize(wnorm);
    vec3 v = normalize(eye - wpos);
    vec3 c = vec3(0.0);
    for (int i = 0; i < num_lights; i++)
    {
        vec4 p = light_position[i];
        vec3 l = p.w == 0.0 ? normalize(p.xyz) : normalize(p.xyz - wpos);
        vec3 h = normalize(l + v);
        c += Ka.rgb * Ia[i].rgb + max(dot(l, n), 0.0) * Kd.rgb * Id[i].rgb
           + pow(max(dot(n, h), 0.0), shininess) * Ks.rgb * Is[i].rgb;
    }
    fragColor = vec4(c, 1.0);
}
