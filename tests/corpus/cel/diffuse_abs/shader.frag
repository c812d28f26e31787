#version 330 core
// Corpus case: bands of abs(l·n): the side away from the light gets bands as if it faced it

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform int cel_levels;

void main()
{
    vec4 lpos = view_matrix * light_position;
    vec3 n = normalize(enorm);
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = normalize(-epos);
    vec3 h = normalize(l + v);

    float levels = float(cel_levels);
    float diffuse_band = floor(abs(dot(l, n)) * levels) / levels;
    float highlight = step(0.5, pow(max(dot(n, h), 0.0), shininess));

    vec4 color = Ka * Ia + Kd * Id * diffuse_band + Ks * Is * highlight;
    fragColor = vec4(color.rgb, 1.0);
}
