#version 330 core
// Accepted variant of the cel solution: the highlight spot is zeroed where the light is behind
// the surface (l·n <= 0). The model solution leaves it ungated, so a spot may remain on the
// unlit side where l·n < 0 but max(n·h, 0)^shininess >= 0.5; both are accepted.
// The vertex shader is the model's (reference/solutions/cel/shader.vert).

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

    float ln = dot(l, n);
    float levels = float(cel_levels);
    float diffuse_band = floor(max(ln, 0.0) * levels) / levels;
    float highlight = ln > 0.0 ? step(0.5, pow(max(dot(n, h), 0.0), shininess)) : 0.0;

    vec4 color = Ka * Ia + Kd * Id * diffuse_band + Ks * Is * highlight;
    fragColor = vec4(color.rgb, 1.0);
}
