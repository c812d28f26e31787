#version 330 core
// Reference fragment shader: cel (toon) shading, the lecture's "discretised diffuse".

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

    float levels = float(cel_levels);
    float diffuse_band = floor(max(dot(l, n), 0.0) * levels) / levels;

    vec4 color = Ka * Ia + Kd * Id * diffuse_band;
    fragColor = vec4(color.rgb, 1.0);
}
