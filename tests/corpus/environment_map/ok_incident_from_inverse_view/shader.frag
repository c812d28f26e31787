#version 330 core
in vec4 p_world;
in vec3 n_world;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is, Ka, Kd, Ks;
uniform float shininess;
uniform float reflectivity;
uniform samplerCube env_map;

void main()
{
    vec3 eye = vec3(inverse(view_matrix)[3]);          // the camera in world space
    vec3 p = p_world.xyz;
    vec3 n = normalize(n_world);
    vec3 incident = normalize(p - eye);                // eye -> fragment
    vec3 l;
    if (light_position.w == 0.0)
        l = normalize(light_position.xyz);
    else
        l = normalize(light_position.xyz - p);
    vec3 h = normalize(l - incident);
    vec4 c = Ka * Ia + max(Kd * dot(l, n) * Id, vec4(0.0)) + Ks * Is * pow(max(dot(n, h), 0.0), shininess);
    vec3 reflected = texture(env_map, reflect(incident, n)).rgb;
    fragColor = vec4(mix(c.rgb, reflected, reflectivity), 1.0);
}
