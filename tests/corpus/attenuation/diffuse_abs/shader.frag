#version 330 core
// Corpus case: abs(l·n) in the diffuse term: the side away from a light is lit as if it faced it

#define MAX_LIGHTS 4

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS], Ia[MAX_LIGHTS], Id[MAX_LIGHTS], Is[MAX_LIGHTS]; // world space, w = 1
uniform vec3 attenuation[MAX_LIGHTS];    // (kc, kl, kq)
uniform vec3 spot_direction[MAX_LIGHTS]; // world space, not unit length
uniform float spot_cutoff[MAX_LIGHTS];   // the cone's half-angle in degrees; 180: a point light
uniform float spot_exponent[MAX_LIGHTS];
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

// the spot factor of light i for l (fragment to light, eye space): 1, the fall-off inside the cone, or 0
float spot_factor(int i, vec3 l)
{
    if (spot_cutoff[i] == 180.0)
        return 1.0;
    vec3 s = normalize(mat3(view_matrix) * spot_direction[i]); // a direction: the view's rotation only
    float c = dot(-l, s);                                       // cosine of the angle off the cone's axis
    return c >= cos(radians(spot_cutoff[i])) ? pow(c, spot_exponent[i]) : 0.0;
}

void main()
{
    vec3 n = normalize(enorm);
    vec3 v = normalize(-epos);
    vec3 color = vec3(0.0);
    for (int i = 0; i < num_lights && i < MAX_LIGHTS; ++i)
    {
        vec3 to_light = (view_matrix * light_position[i]).xyz - epos; // both in eye space
        vec3 l = normalize(to_light);
        float d = length(to_light);                                   // for the attenuation only
        vec3 h = normalize(l + v);
        float att = 1.0 / (attenuation[i].x + attenuation[i].y * d + attenuation[i].z * d * d);
        vec3 diffuse = (Kd * abs(dot(l, n)) * Id[i]).rgb;
        vec3 specular = (Ks * Is[i] * pow(max(dot(n, h), 0.0), shininess)).rgb;
        color += (Ka * Ia[i]).rgb                                     // ambient: not attenuated, no cone
               + att * spot_factor(i, l) * (diffuse + specular);
    }
    fragColor = vec4(color, 1.0);
}
