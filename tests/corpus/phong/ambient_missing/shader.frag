#version 330 core
// Reference fragment shader: Phong, the specular lobe around the mirror direction r.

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
    vec3 r = reflect(-l, n); // mirror of l about n

    vec4 ambient  = Ka * Ia;
    vec4 diffuse  = max(Kd * dot(l, n) * Id, 0.0);
    vec4 specular = Ks * Is * pow(max(dot(r, v), 0.0), shininess);

    fragColor = vec4((diffuse + specular).rgb, 1.0);
}
