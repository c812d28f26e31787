#version 330 core
// Correct variant: helper functions (one takes a sampler2D), inversesqrt() and clamp().

in vec3 epos;
in vec3 enorm;
in vec2 uv;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D diffuse_map;
uniform sampler2D specular_map;

vec3 unit(vec3 x) { return x * inversesqrt(dot(x, x)); }

vec3 fetch(sampler2D map, vec2 at) { return texture(map, at).rgb; }

vec3 toLight(vec4 lpos, vec3 p)
{
    if (lpos.w == 0.0)
        return unit(lpos.xyz);
    return unit(lpos.xyz - p);
}

void main()
{
    vec3 albedo = fetch(diffuse_map, uv);
    vec3 gloss = fetch(specular_map, uv);
    vec3 n = unit(enorm);
    vec3 l = toLight(view_matrix * light_position, epos);
    vec3 h = unit(l + unit(-epos));
    float lambert = clamp(dot(l, n), 0.0, 1.0);
    float lobe = pow(clamp(dot(n, h), 0.0, 1.0), shininess);
    vec3 c = (Ka.rgb * Ia.rgb + Kd.rgb * Id.rgb * lambert) * albedo + Ks.rgb * Is.rgb * gloss * lobe;
    fragColor = vec4(c, 1.0);
}
