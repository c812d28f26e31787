#version 330 core
// Accepted variant of the environment-mapping solution: the specular term is zeroed where the light
// is behind the surface (l·n <= 0), as many textbooks write it. The model solution leaves it ungated,
// so a thin highlight may remain where l·n < 0 but n·h > 0; both are accepted.
// The vertex shader is the model's (reference/solutions/environment_map/shader.vert).

in vec3 wpos;
in vec3 wnorm;

out vec4 fragColor;

uniform vec3 camera_position;            // the eye in world space
uniform vec4 light_position, Ia, Id, Is; // light (position in world space)
uniform vec4 Ka, Kd, Ks;                 // material
uniform float shininess;
uniform float reflectivity;
uniform samplerCube env_map;

void main()
{
    vec3 n = normalize(wnorm);
    vec3 v = normalize(camera_position - wpos);
    vec3 l = light_position.w == 0.0 ? normalize(light_position.xyz) : normalize(light_position.xyz - wpos);
    vec3 h = normalize(l + v);

    float ln = dot(l, n);
    vec4 ambient  = Ka * Ia;
    vec4 diffuse  = max(Kd * ln * Id, 0.0);
    vec4 specular = ln > 0.0 ? Ks * Is * pow(max(dot(n, h), 0.0), shininess) : vec4(0.0);
    vec3 phong = (ambient + diffuse + specular).rgb;

    vec3 reflection = texture(env_map, reflect(-v, n)).rgb;

    fragColor = vec4(mix(phong, reflection, reflectivity), 1.0);
}
