#version 330
// Phong shading. It compiles and renders the ambient term only: add the diffuse and specular terms.

in vec3 eye_position;
in vec3 eye_normal;

uniform vec3 light_in_eye_space;
uniform vec3 ka, kd, ks;
uniform float s;

out vec4 color;

void main()
{
    // TODO: n = normalize(eye_normal), l towards light_in_eye_space, v towards the eye, r = reflect(-l, n)
    color = vec4(ka, 1.0);
}
