#version 330 core
in vec3 epos;
in vec3 enorm;
flat in vec3 light_eye;

out vec4 fragColor;

uniform vec4 Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

void main()
{
    vec3 n = normalize(enorm);
    vec3 to_light = light_eye - epos;
    vec3 l = to_light / length(to_light);
    vec3 v = normalize(-epos);
    vec3 h = normalize(l + v);
    float diffuse = max(dot(n, l), 0.0);
    float specular = pow(clamp(dot(n, h), 0.0, 1.0), shininess);
    fragColor = vec4(Ka.rgb * Ia.rgb + diffuse * Kd.rgb * Id.rgb + specular * Ks.rgb * Is.rgb, 1.0);
}
