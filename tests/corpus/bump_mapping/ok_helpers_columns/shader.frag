#version 330 core
in vec3 p_eye;
in vec3 n_eye;
in vec3 t_eye;
in float handedness;
in vec2 st;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position;
uniform vec4 Ia, Id, Is, Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D normal_map;

vec3 unit(vec3 x) { return x * inversesqrt(dot(x, x)); }

vec3 mapped_normal(vec3 N, vec3 t, float w)
{
    vec3 T = unit(t - dot(t, N) * N);
    vec3 B = -w * cross(T, N);                       // the same as w * cross(N, T)
    vec3 m = texture(normal_map, st).rgb * vec3(2.0) + vec3(-1.0);
    return unit(T * m.x + B * m.y + N * m.z);
}

void main()
{
    vec3 n = mapped_normal(unit(n_eye), t_eye, handedness);
    vec4 light = view_matrix * light_position;
    vec3 l = (light.w != 0.0) ? unit(light.xyz - p_eye) : unit(light.xyz);
    vec3 v = unit(-p_eye);
    vec3 h = unit(v + l);
    float nl = dot(l, n);
    float nh = clamp(dot(n, h), 0.0, 1.0);
    vec3 diffuse = clamp(Kd.rgb * Id.rgb * nl, 0.0, 1.0e9);
    fragColor = vec4(Ka.rgb * Ia.rgb + diffuse + Ks.rgb * Is.rgb * pow(nh, shininess), 1.0);
}
