#version 330 core
// Corpus case: the accepted gated variant written with step(): the highlight times step(0, l·n)

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D diffuse_ramp;

void main()
{
    vec4 lpos = view_matrix * light_position;
    vec3 n = normalize(enorm);
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = normalize(-epos);
    vec3 h = normalize(l + v);

    vec3 band = texture(diffuse_ramp, vec2(max(dot(l, n), 0.0), 0.5)).rgb;
    float highlight = step(0.0, dot(l, n)) * step(0.5, pow(max(dot(n, h), 0.0), shininess));

    vec3 color = Ka.rgb * Ia.rgb + Kd.rgb * Id.rgb * band + Ks.rgb * Is.rgb * highlight;
    fragColor = vec4(color, 1.0);
}
