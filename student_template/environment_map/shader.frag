#version 330 core
// Fragment shader: Blinn-Phong mixed with the reflection of the surroundings, in world space.
//   I = mix(blinn_phong, texture(env_map, r).rgb, reflectivity),   r = reflect(-v, n)

in vec3 wpos;
in vec3 wnorm;

out vec4 fragColor;

uniform vec3 camera_position;            // the eye in WORLD space (it is not at the origin here)
uniform vec4 light_position, Ia, Id, Is; // light_position is in world space; w = 0 directional, w = 1 point
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform float reflectivity;              // the reflection's weight
uniform samplerCube env_map;             // indexed by a world-space direction

void main()
{
    vec3 n = normalize(wnorm);
    vec3 v = normalize(camera_position - wpos);
    vec3 l = light_position.w == 0.0 ? normalize(light_position.xyz) : normalize(light_position.xyz - wpos);
    vec3 h = normalize(l + v);
    vec3 phong = (Ka * Ia + max(Kd * dot(l, n) * Id, 0.0) + Ks * Is * pow(max(dot(n, h), 0.0), shininess)).rgb;

    // TODO: the reflected ray: the ray from the eye to this fragment, mirrored about n (GLSL's reflect()
    //       takes the incident direction, pointing TOWARDS the surface).
    // TODO: look it up in env_map (a world-space direction) and mix it with Blinn-Phong by reflectivity.

    fragColor = vec4(phong, 1.0); // Blinn-Phong only: mix in the reflection
}
