#version 330 core
// Accepted variant of the texture-mapping solution: the specular term is zeroed where the light is
// behind the surface (l·n <= 0), as many textbooks write it. The model solution leaves it ungated,
// so a thin highlight may remain on the rim where l·n < 0 but n·h > 0; both are accepted.
// The vertex shader is the model's (reference/solutions/texture_mapping/shader.vert).

in vec3 epos;
in vec3 enorm;
in vec2 uv;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D diffuse_map;   // sRGB where the scene says so: GL has already decoded it to linear
uniform sampler2D specular_map;  // linear data

void main()
{
    // sample per fragment, with the interpolated uv, so texture detail finer than the mesh survives
    vec3 D = texture(diffuse_map, uv).rgb;
    vec3 S = texture(specular_map, uv).rgb;

    vec4 lpos = view_matrix * light_position;
    vec3 n = normalize(enorm);
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = normalize(-epos);
    vec3 h = normalize(l + v);

    vec3 ambient = Ka.rgb * Ia.rgb * D;
    float ln = dot(l, n);
    vec3 diffuse = max(Kd.rgb * D * ln * Id.rgb, 0.0);
    vec3 specular = ln > 0.0 ? Ks.rgb * S * Is.rgb * pow(max(dot(n, h), 0.0), shininess) : vec3(0.0);
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
