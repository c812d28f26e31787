#version 330 core
// Correct variant: world-space Blinn-Phong; the eye position from the inverse view matrix.

in vec3 wpos;
in vec3 wnorm;
in vec2 st;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D diffuse_map, specular_map;

void main()
{
    vec3 eye = inverse(view_matrix)[3].xyz;
    vec3 n = normalize(wnorm);
    vec3 l = normalize(light_position.xyz - light_position.w * wpos);
    vec3 v = normalize(eye - wpos);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuse_map, st).rgb;
    vec3 gloss = texture(specular_map, st).rgb;
    vec3 c = Ka.rgb * Ia.rgb * albedo + max(Kd.rgb * albedo * Id.rgb * dot(n, l), vec3(0.0))
           + Ks.rgb * gloss * Is.rgb * pow(max(dot(n, h), 0.0), shininess);
    fragColor = vec4(c, 1.0);
}
