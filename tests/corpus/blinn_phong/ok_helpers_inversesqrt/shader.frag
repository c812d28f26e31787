#version 330 core
// Helper functions, inversesqrt() for normalisation, clamp() instead of max().

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

vec3 unit(vec3 x)
{
    return x * inversesqrt(dot(x, x));
}

vec3 direction_to_light(vec4 lpos, vec3 p)
{
    if (lpos.w == 0.0)
        return unit(lpos.xyz);
    return unit(lpos.xyz - p);
}

float lobe(vec3 n, vec3 l, vec3 v, float e)
{
    vec3 h = unit(l + v);
    return pow(clamp(dot(n, h), 0.0, 1.0), e);
}

void main()
{
    vec3 n = unit(enorm);
    vec3 l = direction_to_light(view_matrix * light_position, epos);
    vec3 v = unit(-epos);
    vec3 ambient = Ka.rgb * Ia.rgb;
    vec3 diffuse = Kd.rgb * Id.rgb * clamp(dot(n, l), 0.0, 1.0);
    vec3 specular = Ks.rgb * Is.rgb * lobe(n, l, v, shininess);
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
