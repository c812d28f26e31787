#version 330 core
// Reference fragment shader: Blinn-Phong summed over several lights of either kind.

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
        color += (Ka * Ia[i]).rgb                                  // each light's own ambient
               + max(Ks * dot(l, n) * Id[i], 0.0).rgb
               + (Kd * Is[i] * pow(max(dot(n, h), 0.0), shininess)).rgb;
    }
    fragColor = vec4(color, 1.0);
}
