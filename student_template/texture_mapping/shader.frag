#version 330 core
// Fragment shader: Blinn-Phong with a diffuse map D and a specular map S.
//   I = Ka*Ia*D + max(Kd*D*(l.n)*Id, 0) + Ks*S*Is*max(n.h, 0)^shininess
// l: fragment -> light, v: fragment -> eye, n: unit normal, h = normalize(l + v), all in eye space.
// D colours ambient and diffuse; S scales only the highlight. sRGB maps arrive already decoded:
// use texture() as it is.

in vec3 epos;
in vec3 enorm;
in vec2 uv;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // light_position is in WORLD space; w = 0 directional, w = 1 point
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D diffuse_map;
uniform sampler2D specular_map;

void main()
{
    vec3 D = texture(diffuse_map, uv).rgb;
    // TODO: sample the specular map too.
    // TODO: bring the light into eye space, re-normalise n, compute l, v and h.
    // TODO: the diffuse and specular terms.

    fragColor = vec4(Ka.rgb * Ia.rgb * D, 1.0); // ambient only: replace with the full model
}
