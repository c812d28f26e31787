#version 330 core
// Precision qualifiers, a struct, and the normal matrix computed per fragment.
precision highp float;

in vec3 opos;
in vec3 onorm;

out vec4 fragColor;

uniform mat4 model_matrix, view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform int cel_levels;

struct Surface { vec3 p; vec3 n; };

void main()
{
    mat4 mv = view_matrix * model_matrix;
    mat3 normal_matrix = transpose(inverse(mat3(mv)));
    Surface s = Surface((mv * vec4(opos, 1.0)).xyz, normalize(normal_matrix * onorm));
    vec4 lp = view_matrix * light_position;
    vec3 l = normalize(lp.w == 0.0 ? lp.xyz : lp.xyz - s.p);
    vec3 h = normalize(l + normalize(-s.p));
    mediump float levels = float(cel_levels);
    float band = floor(max(dot(l, s.n), 0.0) * levels) / levels;
    float spot = step(0.5, pow(max(dot(s.n, h), 0.0), shininess));
    fragColor = vec4((Ka * Ia + Kd * Id * band + Ks * Is * spot).rgb, 1.0);
}
