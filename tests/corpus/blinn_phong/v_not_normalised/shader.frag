#version 330 core
// Reference fragment shader: Blinn-Phong, as in the lecture, with the pow() base clamped
// (pow(x, y) is undefined in GLSL for x < 0).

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
    vec3 n = normalize(enorm);                // interpolation shortens the normal
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = -epos;                // the eye sits at the origin
    vec3 h = normalize(l + v);

    vec4 ambient  = Ka * Ia;
    vec4 diffuse  = max(Kd * dot(l, n) * Id, 0.0);
    vec4 specular = Ks * Is * pow(max(dot(n, h), 0.0), shininess);

    fragColor = vec4((ambient + diffuse + specular).rgb, 1.0);
}
