#version 330 core
// Correct variant: world-space toon shading; the eye from the inverse view matrix; the step as a ternary.

in vec3 wpos;
in vec3 wnorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D diffuse_ramp;

void main()
{
    vec3 eye = inverse(view_matrix)[3].xyz;
    vec3 n = normalize(wnorm);
    vec3 l = normalize(light_position.xyz - light_position.w * wpos);
    vec3 h = normalize(l + normalize(eye - wpos));
    float u = max(dot(n, l), 0.0);
    vec3 ramp = texture(diffuse_ramp, vec2(u, 0.5)).rgb;
    float spot = pow(max(dot(n, h), 0.0), shininess) < 0.5 ? 0.0 : 1.0;
    fragColor = vec4(Ka.rgb * Ia.rgb + Kd.rgb * Id.rgb * ramp + Ks.rgb * Is.rgb * spot, 1.0);
}
