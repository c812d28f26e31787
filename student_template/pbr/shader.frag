#version 330 core
// Fragment shader: physically based shading with the Cook-Torrance BRDF.
//   I = ambient*base_color + sum over i < num_lights of (kd*base_color/pi + D*G*F / (4 (n.l)(n.v))) * radiance_i * (n.l)
// l: fragment -> light, v: fragment -> eye, n: unit normal, h = normalize(l + v), all in eye space.
// The handout (assignments/pbr.md) gives D, G, F, kd, the radiance, the tone map and the gamma exactly.

#define MAX_LIGHTS 4
const float PI = 3.14159265358979;

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS]; // WORLD space; w = 0 directional, w = 1 point
uniform vec3 light_color[MAX_LIGHTS];    // radiance (a point light's at distance 1)
uniform vec3 ambient;
uniform vec3 base_color;
uniform float metallic, roughness;

// TODO: GGX / Trowbridge-Reitz, with alpha = roughness * roughness.
float distribution(float nh)
{
    return 0.0;
}

// TODO: Smith-Schlick G1(n.l) * G1(n.v) with k = (roughness + 1)^2 / 8 (the k for direct lights).
float geometry(float nl, float nv)
{
    return 0.0;
}

// TODO: Schlick's Fresnel from h.v, with F0 = mix(vec3(0.04), base_color, metallic).
vec3 fresnel(float hv)
{
    return vec3(0.0);
}

void main()
{
    vec3 color = ambient * base_color;

    // TODO: for each light: l and its radiance (a point light falls off as 1 / d^2), h, the dot products,
    //       then the specular D*G*F / (4 (n.l)(n.v)) and the diffuse kd*base_color/pi with kd = (1 - F)(1 - metallic).

    // TODO: tone-map with Reinhard, color / (1 + color), then encode with gamma 2.2.
    fragColor = vec4(color, 1.0); // ambient only: replace with the full model
}
