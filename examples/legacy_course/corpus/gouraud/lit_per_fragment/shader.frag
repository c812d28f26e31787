#version 120
// MISTAKE: Blinn-Phong evaluated per fragment (Phong shading); the assignment asks for it per vertex.

uniform vec3 lightDirection;
uniform vec4 lightAmbient, lightDiffuse, lightSpecular;
uniform vec4 materialAmbient, materialDiffuse, materialSpecular;
uniform float materialShininess;

varying vec3 position;
varying vec3 normal;

void main()
{
    vec3 n = normalize(normal);
    vec3 l = normalize(lightDirection);
    vec3 v = normalize(-position);
    vec3 h = normalize(l + v);
    vec4 color = lightAmbient * materialAmbient
               + max(dot(n, l), 0.0) * lightDiffuse * materialDiffuse
               + pow(max(dot(n, h), 0.0), materialShininess) * lightSpecular * materialSpecular;
    gl_FragColor = vec4(color.rgb, 1.0);
}
