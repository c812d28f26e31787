#version 330 core
// Reference fragment shader: Phong under a directional light given as the way its light travels.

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
    vec3 n = eyeNormal;                 // MISTAKE: not normalised
    vec3 l = -lightTravel;              // towards the light
    vec3 v = normalize(-eyePosition);   // towards the eye
    vec3 r = reflect(-l, n);
    vec3 c = albedo.rgb;
    vec3 color = ambient * c
               + max(dot(n, l), 0.0) * lightColor * c
               + pow(max(dot(r, v), 0.0), shininess) * lightColor * specular;
    fragColor = vec4(color, 1.0);
}
