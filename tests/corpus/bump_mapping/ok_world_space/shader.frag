#version 330 core
in vec3 world_position;
in vec3 world_normal;
in vec3 world_tangent;
in float tangent_sign;
in vec2 tex;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D normal_map;

void main()
{
    vec3 eye = inverse(view_matrix)[3].xyz;        // the camera's position in world space
    vec3 N = normalize(world_normal);
    vec3 T = normalize(world_tangent - N * dot(N, world_tangent));
    vec3 B = tangent_sign * cross(N, T);
    vec3 m = texture(normal_map, tex).rgb * 2.0 - 1.0;
    vec3 n = normalize(m.x * T + m.y * B + m.z * N);

    vec3 l = normalize(light_position.xyz - light_position.w * world_position);
    vec3 v = normalize(eye - world_position);
    vec3 h = normalize(l + v);

    vec4 c = Ka * Ia + max(Kd * Id * dot(n, l), vec4(0.0)) + Ks * Is * pow(max(dot(n, h), 0.0), shininess);
    fragColor = vec4(c.rgb, 1.0);
}
