#version 330 core
// Correct variant: helper functions, inversesqrt() and clamp(); the ramp sampled through a function.

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D diffuse_ramp;

vec3 unit(vec3 x) { return x * inversesqrt(dot(x, x)); }

vec3 rampColour(sampler2D ramp, float lambert) { return texture(ramp, vec2(clamp(lambert, 0.0, 1.0), 0.5)).rgb; }

void main()
{
    vec4 lpos = view_matrix * light_position;
    vec3 n = unit(enorm);
    vec3 l = lpos.w == 0.0 ? unit(lpos.xyz) : unit(lpos.xyz - epos);
    vec3 h = unit(l + unit(-epos));
    float spot = step(0.5, pow(clamp(dot(n, h), 0.0, 1.0), shininess));
    vec3 c = Ka.rgb * Ia.rgb + Kd.rgb * Id.rgb * rampColour(diffuse_ramp, dot(l, n)) + Ks.rgb * Is.rgb * spot;
    fragColor = vec4(c, 1.0);
}
