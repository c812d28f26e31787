#version 330
// Reference fragment shader: Phong under a white light given in eye space.

in vec3 eye_position;
in vec3 eye_normal;

uniform vec3 light_in_eye_space;
uniform vec3 ka, kd, ks;
uniform float s;

out vec4 color;

void main()
{
    vec3 n = normalize(eye_normal);
    vec3 l = normalize(light_in_eye_space - eye_position);
    vec3 v = normalize(-eye_position);
    vec3 r = reflect(-l, n);
    color = vec4(ka + kd * max(dot(n, l), 0.0) + ks * pow(max(dot(r, v), 0.0), s), 1.0);
}
