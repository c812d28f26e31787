#version 330 core
// Fragment shader: Blinn-Phong over several lights, each attenuated by distance and possibly a spotlight.
//   I = sum over i < num_lights of  Ka*Ia[i] + att_i * spot_i * (diffuse_i + specular_i)
//   diffuse_i = max(Kd*(l_i.n)*Id[i], 0),  specular_i = Ks*Is[i]*max(n.h_i, 0)^shininess
// The handout (assignments/attenuation.md) gives att_i and spot_i exactly.

#define MAX_LIGHTS 4

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS], Ia[MAX_LIGHTS], Id[MAX_LIGHTS], Is[MAX_LIGHTS]; // WORLD space, w = 1
uniform vec3 attenuation[MAX_LIGHTS];    // (kc, kl, kq)
uniform vec3 spot_direction[MAX_LIGHTS]; // WORLD space, not unit length
uniform float spot_cutoff[MAX_LIGHTS];   // DEGREES; 180 means a point light (no cone)
uniform float spot_exponent[MAX_LIGHTS];
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

// TODO: the distance attenuation 1 / (kc + kl*d + kq*d*d), d the distance from the fragment to the light.
float distance_attenuation(int i, float d)
{
    return 1.0;
}

// TODO: the spot factor of light i for l (from the fragment to the light, eye space):
//       1 for a point light (spot_cutoff 180); inside the cone (-l.s)^spot_exponent; 0 outside the cone.
//       s is spot_direction[i] moved to eye space and normalised; spot_cutoff is in degrees.
float spot_factor(int i, vec3 l)
{
    return 1.0;
}

void main()
{
    vec3 n = normalize(enorm);
    vec3 v = normalize(-epos);
    vec3 color = vec3(0.0);
    for (int i = 0; i < num_lights && i < MAX_LIGHTS; ++i)
    {
        vec3 to_light = (view_matrix * light_position[i]).xyz - epos;
        vec3 l = normalize(to_light);
        vec3 h = normalize(l + v);
        vec3 diffuse = max(Kd * dot(l, n) * Id[i], 0.0).rgb;
        vec3 specular = (Ks * Is[i] * pow(max(dot(n, h), 0.0), shininess)).rgb;
        // TODO: which terms do the attenuation and the spot factor scale, and which not?
        color += (Ka * Ia[i]).rgb + distance_attenuation(i, length(to_light)) * spot_factor(i, l) * (diffuse + specular);
    }
    fragColor = vec4(color, 1.0);
}
