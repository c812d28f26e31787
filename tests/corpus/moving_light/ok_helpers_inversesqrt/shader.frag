#version 330 core
in vec3 epos;
in vec3 onorm;

out vec4 fragColor;

uniform mat4 model_matrix, view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

vec3 unit(vec3 x) { return x * inversesqrt(dot(x, x)); }

vec3 blinn_phong(vec3 p, vec3 n, vec3 light)
{
    vec3 l = unit(light - p);
    vec3 v = unit(-p);
    vec3 h = unit(l + v);
    vec3 ambient = (Ka * Ia).rgb;
    vec3 diffuse = (Kd * Id).rgb * max(dot(l, n), 0.0);
    vec3 specular = (Ks * Is).rgb * pow(max(dot(n, h), 0.0), shininess);
    return ambient + diffuse + specular;
}

void main()
{
    mat3 normal_matrix = transpose(inverse(mat3(view_matrix * model_matrix)));
    vec4 light = view_matrix * light_position;
    fragColor = vec4(blinn_phong(epos, unit(normal_matrix * onorm), light.xyz / light.w), 1.0);
}
