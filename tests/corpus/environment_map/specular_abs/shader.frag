#version 330 core
// Corpus case specular_abs: abs() instead of max() in the specular base.

in vec3 wpos;
in vec3 wnorm;

out vec4 fragColor;

uniform vec3 camera_position;            // the eye in world space
uniform vec4 light_position, Ia, Id, Is; // light (position in world space)
uniform vec4 Ka, Kd, Ks;                 // material
uniform float shininess;
uniform float reflectivity;              // 0: Blinn-Phong only, 1: a perfect mirror
uniform samplerCube env_map;             // the surroundings, indexed by a world-space direction

void main()
{
    vec3 n = normalize(wnorm);                       // interpolation shortens the normal
    vec3 v = normalize(camera_position - wpos);      // fragment -> eye (the eye is not at the origin here)
    vec3 l = light_position.w == 0.0 ? normalize(light_position.xyz) : normalize(light_position.xyz - wpos);
    vec3 h = normalize(l + v);

    vec4 ambient  = Ka * Ia;
    vec4 diffuse  = max(Kd * dot(l, n) * Id, 0.0);
    vec4 specular = Ks * Is * pow(abs(dot(n, h)), shininess);   // MISTAKE: abs() lights the rim when the light is behind
    vec3 phong = (ambient + diffuse + specular).rgb;

    vec3 r = reflect(-v, n);                         // the eye ray (eye -> fragment) mirrored about n
    vec3 reflection = texture(env_map, r).rgb;

    fragColor = vec4(mix(phong, reflection, reflectivity), 1.0);
}
