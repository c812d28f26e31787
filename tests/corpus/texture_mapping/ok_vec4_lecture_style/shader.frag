#version 330 core
// Correct variant: the lecture's vec4 arithmetic throughout, the texels kept as vec4.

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

void main()
{
    vec4 diffuse_texel = texture(diffuse_map, uv);
    vec4 specular_texel = texture(specular_map, uv);
    vec4 lpos = view_matrix * light_position;
    vec3 n = normalize(enorm);
    vec3 l = normalize(lpos.w == 0.0 ? lpos.xyz : lpos.xyz - epos);
    vec3 h = normalize(l + normalize(-epos));
    vec4 I = Ka * Ia * diffuse_texel
           + max(Kd * diffuse_texel * dot(l, n) * Id, 0.0)
           + Ks * specular_texel * Is * pow(max(dot(n, h), 0.0), shininess);
    fragColor = vec4(I.rgb, 1.0);
}
