#version 330 core
// Accepted variant of the normal-mapping solution: the specular term is zeroed where the light is
// behind the (perturbed) surface, l·n <= 0, as many textbooks write it. The model solution leaves it
// ungated, so a thin highlight may remain where l·n < 0 but n·h > 0; both are accepted.
// The vertex shader is the model's (reference/solutions/bump_mapping/shader.vert).

in vec3 epos;
in vec3 enorm;
in vec4 etangent;
in vec2 uv;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // light (position in world space)
uniform vec4 Ka, Kd, Ks;                 // material
uniform float shininess;
uniform sampler2D normal_map;            // RGB = tangent-space normal * 0.5 + 0.5

void main()
{
    vec3 N = normalize(enorm);
    vec3 T = normalize(etangent.xyz - N * dot(N, etangent.xyz));
    vec3 B = etangent.w * cross(N, T);
    vec3 m = texture(normal_map, uv).rgb * 2.0 - 1.0;
    vec3 n = normalize(mat3(T, B, N) * m);

    vec4 lpos = view_matrix * light_position;
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = normalize(-epos);
    vec3 h = normalize(l + v);

    float ln = dot(l, n);
    vec4 ambient  = Ka * Ia;
    vec4 diffuse  = max(Kd * ln * Id, 0.0);
    vec4 specular = ln > 0.0 ? Ks * Is * pow(max(dot(n, h), 0.0), shininess) : vec4(0.0);

    fragColor = vec4((ambient + diffuse + specular).rgb, 1.0);
}
