#version 330 core
// Corpus case: the accepted gated variant written with a float factor: specular times float(l·n > 0), r built by hand

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

void main()
{
    vec4 lpos = view_matrix * light_position;
    vec3 n = normalize(enorm);
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = normalize(-epos);
    float ln = dot(l, n);
    vec3 r = 2.0 * ln * n - l; // reflect(-l, n) written out

    vec4 ambient  = Ka * Ia;
    vec4 diffuse  = Kd * Id * max(ln, 0.0);
    vec4 specular = float(ln > 0.0) * Ks * Is * pow(max(dot(r, v), 0.0), shininess);

    fragColor = vec4((ambient + diffuse + specular).rgb, 1.0);
}
