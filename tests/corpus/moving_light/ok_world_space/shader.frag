#version 330 core
// World-space shading: the moving light is used where the host put it (world space), the eye is
// recovered from the view matrix (the translation column of its inverse).

in vec3 wpos;
in vec3 wnorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

void main()
{
    vec3 eye = inverse(view_matrix)[3].xyz;
    vec3 n = normalize(wnorm);
    vec3 l = normalize(light_position.xyz - wpos);
    vec3 v = normalize(eye - wpos);
    vec3 h = normalize(l + v);
    vec3 c = (Ka * Ia).rgb + max(dot(l, n), 0.0) * (Kd * Id).rgb + pow(max(dot(n, h), 0.0), shininess) * (Ks * Is).rgb;
    fragColor = vec4(c, 1.0);
}
