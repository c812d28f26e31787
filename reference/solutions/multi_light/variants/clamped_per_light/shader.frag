#version 330 core
// Accepted variant of the several-lights solution: each light's contribution is clamped to [0, 1]
// before the sum (as a fixed-function pipeline would), where the model clamps only the sum (the
// screen does). They differ only where one light alone is brighter than 1; both are accepted.
// The vertex shader is the model's.

#define MAX_LIGHTS 8

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS], Ia[MAX_LIGHTS], Id[MAX_LIGHTS], Is[MAX_LIGHTS];
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

void main()
{
    vec3 n = normalize(enorm);
    vec3 v = normalize(-epos);
    vec3 color = vec3(0.0);
    for (int i = 0; i < num_lights && i < MAX_LIGHTS; ++i)
    {
        vec4 lpos = view_matrix * light_position[i];
        vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
        vec3 h = normalize(l + v);
        vec3 light = (Ka * Ia[i]).rgb
                   + max(Kd * dot(l, n) * Id[i], 0.0).rgb
                   + (Ks * Is[i] * pow(max(dot(n, h), 0.0), shininess)).rgb;
        color += clamp(light, 0.0, 1.0);
    }
    fragColor = vec4(color, 1.0);
}
