#version 300 es
precision highp float;
struct Light { vec3 position; vec3 ambient; vec3 diffuse; vec3 specular; };
in vec3 v_position;
in vec3 v_normal;
uniform Light u_light;
uniform vec3 u_ka;
uniform vec3 u_kd;
uniform vec3 u_ks;
uniform float u_shininess;
out vec4 o_color;
vec3 unit(vec3 x) { return x * inversesqrt(dot(x, x)); }
void main()
{
    vec3 n = unit(v_normal);
    vec3 to_light = unit(u_light.position - v_position);
    vec3 to_eye = unit(vec3(0.0) - v_position);
    float diffuse = clamp(dot(n, to_light), 0.0, 1.0);
    float specular = pow(max(dot(n, unit(to_light + to_eye)), 0.0), u_shininess);
    o_color = vec4(u_ka * u_light.ambient + u_kd * u_light.diffuse * diffuse + u_ks * u_light.specular * specular, 1.0);
}
