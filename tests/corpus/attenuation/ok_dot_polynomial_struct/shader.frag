#version 330 core
// A Light struct, a while loop, the attenuation as one dot product, the cone with step().
precision highp float;
#define MAX_LIGHTS 4

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS], Ia[MAX_LIGHTS], Id[MAX_LIGHTS], Is[MAX_LIGHTS];
uniform vec3 attenuation[MAX_LIGHTS], spot_direction[MAX_LIGHTS];
uniform float spot_cutoff[MAX_LIGHTS], spot_exponent[MAX_LIGHTS];
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

struct Light { vec3 position; vec3 ambient, diffuse, specular; vec3 k; vec3 axis; float cos_cutoff; float exponent; bool spot; };

Light light_at(int i)
{
    mat3 rot = mat3(view_matrix);
    return Light((view_matrix * light_position[i]).xyz, Ia[i].rgb, Id[i].rgb, Is[i].rgb, attenuation[i],
                 normalize(rot * spot_direction[i]), cos(radians(spot_cutoff[i])), spot_exponent[i],
                 spot_cutoff[i] != 180.0);
}

void main()
{
    vec3 n = normalize(enorm);
    vec3 v = normalize(-epos);
    vec3 c = vec3(0.0);
    int i = 0;
    while (i < num_lights)
    {
        Light L = light_at(i);
        vec3 to_light = L.position - epos;
        float d2 = dot(to_light, to_light);
        float d = sqrt(d2);
        vec3 l = to_light * inversesqrt(d2);
        float att = 1.0 / dot(L.k, vec3(1.0, d, d2));
        float spot = 1.0;
        if (L.spot)
        {
            float cs = dot(L.axis, -l);
            spot = step(L.cos_cutoff, cs) * pow(max(cs, 1e-6), L.exponent);
        }
        c += Ka.rgb * L.ambient;
        c += att * spot * (Kd.rgb * L.diffuse * max(dot(n, l), 0.0)
                           + Ks.rgb * L.specular * pow(max(dot(n, normalize(l + v)), 0.0), shininess));
        i++;
    }
    fragColor = vec4(c, 1.0);
}
