#version 330 core
// Phong shading under a travelling light. It compiles and renders the ambient term only: add the diffuse
// and the specular terms.

in vec3 eyePosition;
in vec3 eyeNormal;
in vec4 albedo;

uniform vec3 lightTravel; // eye space, unit length: the light travels along it
uniform vec3 lightColor;
uniform vec3 ambient;
uniform vec3 specular;
uniform float shininess;

out vec4 fragColor;

void main()
{
    // TODO: n = normalize(eyeNormal); l towards the light (lightTravel is the way its light goes);
    // v towards the eye; r = reflect(-l, n); the albedo is the vertex colour
    fragColor = vec4(ambient * albedo.rgb, 1.0);
}
