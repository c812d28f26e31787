#version 330 core
// Cel shading in world space.

in vec3 wpos;
in vec3 wnorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform int cel_levels;

void main()
{
    vec3 eye = inverse(view_matrix)[3].xyz;
    vec3 n = normalize(wnorm);
    vec3 l = light_position.w == 0.0 ? normalize(light_position.xyz) : normalize(light_position.xyz - wpos);
    vec3 v = normalize(eye - wpos);
    vec3 h = normalize(l + v);
    float k = float(cel_levels);
    float band = floor(max(dot(n, l), 0.0) * k) / k;
    float spot = step(0.5, pow(max(dot(h, n), 0.0), shininess));
    fragColor = vec4((Ka * Ia).rgb + band * (Kd * Id).rgb + spot * (Ks * Is).rgb, 1.0);
}
