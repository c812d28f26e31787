#version 330 core
// Reference fragment shader: physically based shading with the Cook-Torrance microfacet BRDF.
//   I = ambient*base_color + sum_i (kd*base_color/pi + D*G*F / (4 (n.l)(n.v))) * radiance_i * (n.l)
//   D: GGX with alpha = roughness^2;  G: Smith-Schlick, k = (roughness + 1)^2 / 8 (direct lights);
//   F: Schlick from h.v, F0 = mix(0.04, base_color, metallic);  kd = (1 - F)(1 - metallic)
// then the Reinhard tone map c / (1 + c) and the gamma encoding c^(1/2.2): the framebuffer is not sRGB.

#define MAX_LIGHTS 4
const float PI = 3.14159265358979;

in vec3 wpos;
in vec3 wnorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS]; // WORLD space; w = 0 directional, w = 1 point
uniform vec3 light_color[MAX_LIGHTS];    // radiance (a point light's at distance 1)
uniform vec3 ambient;
uniform vec3 base_color;
uniform float metallic, roughness;

void main()
{
    vec3 eye = inverse(view_matrix)[3].xyz; // the camera in world space
    vec3 n = normalize(wnorm);
    vec3 v = normalize(eye - wpos);
    float nv = max(dot(n, v), 0.0);
    float alpha = roughness * roughness;
    float a2 = alpha * alpha;
    float k = (roughness + 1.0) * (roughness + 1.0) / 8.0;
    vec3 f0 = mix(vec3(0.04), base_color, metallic);

    vec3 color = ambient * base_color;
    for (int i = 0; i < num_lights && i < MAX_LIGHTS; ++i)
    {
        vec4 lpos = light_position[i]; // world space throughout
        vec3 l, radiance;
        if (lpos.w == 0.0)
        {
            l = normalize(lpos.xyz);
            radiance = light_color[i];
        }
        else
        {
            vec3 to_light = lpos.xyz - wpos;
            l = normalize(to_light);
            radiance = light_color[i] / dot(to_light, to_light); // falls off as 1/d^2
        }
        float nl = max(dot(n, l), 0.0);
        if (nl <= 0.0)
            continue;
        vec3 h = normalize(l + v);
        float nh = max(dot(n, h), 0.0);
        float hv = clamp(dot(h, v), 0.0, 1.0);

        float denom = nh * nh * (a2 - 1.0) + 1.0;
        float D = a2 / (PI * denom * denom);
        float G = (nl / (nl * (1.0 - k) + k)) * (nv / (nv * (1.0 - k) + k));
        vec3 F = f0 + (1.0 - f0) * pow(1.0 - hv, 5.0);
        vec3 specular = nv > 0.0 ? D * G * F / (4.0 * nl * nv) : vec3(0.0);
        vec3 kd = (1.0 - F) * (1.0 - metallic);

        color += (kd * base_color / PI + specular) * radiance * nl;
    }
    color = color / (1.0 + color);       // Reinhard tone map
    color = pow(color, vec3(1.0 / 2.2)); // gamma encoding
    fragColor = vec4(color, 1.0);
}
