#version 330 core
// World space throughout: the eye from the inverse view matrix, lights and spot directions as given.

in vec3 wpos;
in vec3 wnorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[4], Ia[4], Id[4], Is[4];
uniform vec3 attenuation[4], spot_direction[4];
uniform float spot_cutoff[4], spot_exponent[4];
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

void main()
{
    vec3 eye = inverse(view_matrix)[3].xyz;
    vec3 n = normalize(wnorm);
    vec3 v = normalize(eye - wpos);
    vec3 sum = vec3(0.0);
    for (int i = 0; i < num_lights; i++)
    {
        vec3 L = light_position[i].xyz - wpos;
        float d = length(L);
        vec3 l = normalize(L);
        float att = 1.0 / (attenuation[i][0] + d * (attenuation[i][1] + d * attenuation[i][2]));
        float spot = 1.0;
        if (spot_cutoff[i] != 180.0)
        {
            float c = dot(-l, normalize(spot_direction[i]));
            spot = c < cos(radians(spot_cutoff[i])) ? 0.0 : pow(c, spot_exponent[i]);
        }
        vec3 h = normalize(l + v);
        vec3 direct = max(Kd.rgb * Id[i].rgb * dot(l, n), vec3(0.0))
                    + Ks.rgb * Is[i].rgb * pow(max(dot(n, h), 0.0), shininess);
        sum += Ka.rgb * Ia[i].rgb + att * spot * direct;
    }
    fragColor = vec4(sum, 1.0);
}
