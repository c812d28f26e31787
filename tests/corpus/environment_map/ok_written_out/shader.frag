#version 330 core
in vec3 world_pos;
in vec3 world_normal;

out vec4 fragColor;

uniform vec3 camera_position;
uniform vec4 light_position;
uniform vec4 Ia, Id, Is, Ka, Kd, Ks;
uniform float shininess, reflectivity;
uniform samplerCube env_map;

vec3 unit(vec3 x) { return x * inversesqrt(dot(x, x)); }

vec3 mirror(vec3 to_eye, vec3 n) { return 2.0 * dot(n, to_eye) * n - to_eye; }

void main()
{
    vec3 n = unit(world_normal);
    vec3 v = unit(camera_position - world_pos);
    vec3 l = unit(light_position.xyz - light_position.w * world_pos);
    vec3 h = unit(l + v);
    vec3 blinn_phong = Ka.rgb * Ia.rgb
                     + max(Kd.rgb * Id.rgb * dot(n, l), vec3(0.0))
                     + Ks.rgb * Is.rgb * pow(clamp(dot(n, h), 0.0, 1.0), shininess);
    vec3 env = texture(env_map, mirror(v, n)).rgb;
    fragColor = vec4((1.0 - reflectivity) * blinn_phong + reflectivity * env, 1.0);
}
