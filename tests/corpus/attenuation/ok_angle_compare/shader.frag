#version 330 core
// The cone tested on angles (degrees of acos) instead of cosines; a point light is any cutoff above 90.

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[4];
uniform vec4 Ia[4];
uniform vec4 Id[4];
uniform vec4 Is[4];
uniform vec3 attenuation[4];
uniform vec3 spot_direction[4];
uniform float spot_cutoff[4];
uniform float spot_exponent[4];
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

float cone(vec3 l, int i)
{
    if (spot_cutoff[i] > 90.0)   // 180: a point light
        return 1.0;
    vec3 axis = normalize((view_matrix * vec4(spot_direction[i], 0.0)).xyz);
    float cos_angle = clamp(dot(-l, axis), -1.0, 1.0);
    float angle = degrees(acos(cos_angle));
    if (angle > spot_cutoff[i])
        return 0.0;
    return pow(cos_angle, spot_exponent[i]);
}

void main()
{
    vec3 n = normalize(enorm);
    vec3 v = normalize(-epos);
    vec3 ambient = vec3(0.0), lit = vec3(0.0);
    for (int i = 0; i < num_lights; ++i)
    {
        vec3 lp = vec3(view_matrix * light_position[i]);
        float d = distance(lp, epos);
        vec3 l = (lp - epos) / d;
        float k = cone(l, i) / (attenuation[i].x + attenuation[i].y * d + attenuation[i].z * d * d);
        ambient += Ka.rgb * Ia[i].rgb;
        lit += k * (max(dot(l, n), 0.0) * Kd.rgb * Id[i].rgb
                    + pow(max(dot(n, normalize(l + v)), 0.0), shininess) * Ks.rgb * Is[i].rgb);
    }
    fragColor = vec4(ambient + lit, 1.0);
}
