#version 330 core
// A constant-bound loop that breaks at num_lights; one helper per light.
#define MAX_LIGHTS 8

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS], Ia[MAX_LIGHTS], Id[MAX_LIGHTS], Is[MAX_LIGHTS];
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

vec3 unit(vec3 x) { return x * inversesqrt(dot(x, x)); }

vec3 shade(int i, vec3 p, vec3 n, vec3 v)
{
    vec4 lp = view_matrix * light_position[i];
    vec3 l = lp.w == 0.0 ? unit(lp.xyz) : unit(lp.xyz - p);
    vec3 h = unit(l + v);
    vec3 ambient = Ka.rgb * Ia[i].rgb;
    vec3 diffuse = Kd.rgb * Id[i].rgb * clamp(dot(n, l), 0.0, 1.0);
    vec3 specular = Ks.rgb * Is[i].rgb * pow(clamp(dot(n, h), 0.0, 1.0), shininess);
    return ambient + diffuse + specular;
}

void main()
{
    vec3 n = unit(enorm);
    vec3 v = unit(-epos);
    vec3 sum = vec3(0.0);
    for (int i = 0; i < MAX_LIGHTS; ++i)
    {
        if (i >= num_lights)
            break;
        sum += shade(i, epos, n, v);
    }
    fragColor = vec4(sum, 1.0);
}
