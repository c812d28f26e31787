#version 330 core
in vec3 eye_position;
in vec3 eye_normal;
uniform vec3 light_in_eye_space, ka, kd, ks;
uniform float s;
out vec4 color;
void main()
{
    vec3 N = normalize(eye_normal), L = normalize(light_in_eye_space - eye_position), V = normalize(-eye_position);
    float NdotL = dot(N, L);
    vec3 R = 2.0 * NdotL * N - L;
    color = vec4(ka + kd * max(NdotL, 0.0) + ks * pow(max(dot(R, V), 0.0), s), 1.0);
}
