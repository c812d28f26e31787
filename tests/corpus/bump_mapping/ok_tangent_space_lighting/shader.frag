#version 330 core
// Lighting in tangent space: the basis is orthonormal, so its transpose is its inverse and dot
// products are the same in either space.

in vec3 epos;
in vec3 enorm;
in vec4 etangent;
in vec2 uv;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D normal_map;

void main()
{
    vec3 N = normalize(enorm);
    vec3 T = normalize(etangent.xyz - dot(etangent.xyz, N) * N);
    vec3 B = cross(N, T) * etangent.w;
    mat3 to_tangent = transpose(mat3(T, B, N));    // eye space -> tangent space

    vec4 lpos = view_matrix * light_position;
    vec3 l_eye = lpos.w == 0.0 ? lpos.xyz : lpos.xyz - epos;
    vec3 l = normalize(to_tangent * normalize(l_eye));
    vec3 v = normalize(to_tangent * normalize(-epos));
    vec3 n = normalize(2.0 * texture(normal_map, uv).xyz - vec3(1.0));
    vec3 h = normalize(l + v);

    vec3 color = (Ka * Ia).rgb
               + max(Kd.rgb * Id.rgb * dot(l, n), vec3(0.0))
               + (Ks * Is).rgb * pow(max(dot(n, h), 0.0), shininess);
    fragColor = vec4(color, 1.0);
}
