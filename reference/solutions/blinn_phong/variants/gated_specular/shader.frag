#version 330 core
// Accepted variant of the Blinn-Phong solution: the specular term is zeroed where the light is
// behind the surface (l·n <= 0), as many textbooks write it. The model solution leaves it ungated,
// so a thin highlight may remain on the rim where l·n < 0 but n·h > 0; both are accepted.
// The vertex shader is the model's (reference/solutions/blinn_phong/shader.vert).

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // light (position in world space)
uniform vec4 Ka, Kd, Ks;                 // material
uniform float shininess;

void main()
{
    vec4 lpos = view_matrix * light_position; // to eye space
    vec3 n = normalize(enorm);
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = normalize(-epos);
    vec3 h = normalize(l + v);

    float ln = dot(l, n);
    vec4 ambient  = Ka * Ia;
    vec4 diffuse  = max(Kd * ln * Id, 0.0);
    vec4 specular = ln > 0.0 ? Ks * Is * pow(max(dot(n, h), 0.0), shininess) : vec4(0.0);

    fragColor = vec4((ambient + diffuse + specular).rgb, 1.0);
}
