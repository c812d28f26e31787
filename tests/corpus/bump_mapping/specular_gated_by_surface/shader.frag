#version 330 core
// Reference fragment shader: Blinn-Phong with the normal read from a tangent-space normal map.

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
    // the TBN basis at this fragment: interpolation shortens N and T and tilts T off the surface,
    // so N is normalised and T made perpendicular to it again (Gram-Schmidt) before B is built
    vec3 N = normalize(enorm);
    vec3 T = normalize(etangent.xyz - N * dot(N, etangent.xyz));
    vec3 B = etangent.w * cross(N, T);   // w = -1 where the texture is mirrored along v
    vec3 m = texture(normal_map, uv).rgb * 2.0 - 1.0;   // [0, 1] -> [-1, 1]
    vec3 n = normalize(mat3(T, B, N) * m);              // tangent space -> eye space

    vec4 lpos = view_matrix * light_position;           // to eye space
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = normalize(-epos);                          // the eye sits at the origin
    vec3 h = normalize(l + v);

    vec4 ambient  = Ka * Ia;
    vec4 diffuse  = max(Kd * dot(l, n) * Id, 0.0);
    vec4 specular = vec4(0.0);
    if (dot(N, l) > 0.0) {          // the surface itself faces the light (not accepted: see case.yaml)
        specular = Ks * Is * pow(max(dot(n, h), 0.0), shininess);
    }

    fragColor = vec4((ambient + diffuse + specular).rgb, 1.0);
}
