#version 330 core
// A Light struct filled from the arrays, a while loop, per-fragment normal matrix.
precision highp float;
#define MAX_LIGHTS 8

in vec3 opos;
in vec3 onorm;

out vec4 fragColor;

uniform mat4 model_matrix, view_matrix;
uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS], Ia[MAX_LIGHTS], Id[MAX_LIGHTS], Is[MAX_LIGHTS];
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

struct Light { vec4 position; vec3 ambient; vec3 diffuse; vec3 specular; };

Light light_at(int i)
{
    return Light(view_matrix * light_position[i], Ia[i].rgb, Id[i].rgb, Is[i].rgb);
}

void main()
{
    mat4 mv = view_matrix * model_matrix;
    vec3 p = (mv * vec4(opos, 1.0)).xyz;
    vec3 n = normalize(transpose(inverse(mat3(mv))) * onorm);
    vec3 v = normalize(-p);
    vec3 c = vec3(0.0);
    int i = 0;
    while (i < min(num_lights, MAX_LIGHTS))
    {
        Light L = light_at(i);
        vec3 l = normalize(L.position.xyz - L.position.w * p);
        c += Ka.rgb * L.ambient + Kd.rgb * L.diffuse * max(dot(n, l), 0.0)
           + Ks.rgb * L.specular * pow(max(dot(n, normalize(l + v)), 0.0), shininess);
        i++;
    }
    fragColor = vec4(c, 1.0);
}
