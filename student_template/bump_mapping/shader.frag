#version 330 core
// Fragment shader: Blinn-Phong with the normal read from a tangent-space normal map.
//   n = normalize(mat3(T, B, N) * (2 * texture(normal_map, uv).rgb - 1))
//   N = normalize(normal), T = normalize(t - N * dot(N, t)), B = w * cross(N, T)

in vec3 epos;
in vec3 enorm;
in vec4 etangent;
in vec2 uv;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // light_position is in WORLD space; w = 0 directional, w = 1 point
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D normal_map;            // RGB = tangent-space normal * 0.5 + 0.5

void main()
{
    vec3 N = normalize(enorm);

    // TODO: the TBN basis. Interpolation tilts the tangent out of the surface: make it perpendicular
    //       to N again and normalise it, then build the bitangent from N, T and the sign etangent.w.
    // TODO: read the normal map at uv and remap the texel from [0, 1] to [-1, 1].
    // TODO: carry the map's normal from tangent space to eye space with the basis, and normalise it.
    vec3 n = N;   // the geometric normal: replace it with the mapped one

    // Blinn-Phong, as in the first assignment
    vec4 lpos = view_matrix * light_position;
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = normalize(-epos);
    vec3 h = normalize(l + v);
    vec4 color = Ka * Ia + max(Kd * dot(l, n) * Id, 0.0) + Ks * Is * pow(max(dot(n, h), 0.0), shininess);

    fragColor = vec4(color.rgb, 1.0);
}
