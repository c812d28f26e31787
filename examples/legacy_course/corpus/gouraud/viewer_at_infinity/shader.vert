#version 120
// Reference vertex shader (GLSL 1.20): Gouraud shading, Blinn-Phong evaluated once per vertex in eye space.

attribute vec3 vertexPosition;
attribute vec3 vertexNormal;

uniform mat4 modelViewMatrix;
uniform mat4 projectionMatrix;
uniform mat3 normalMatrix;    // inverse transpose of mat3(modelViewMatrix), computed by the host
uniform vec3 lightDirection;  // eye space, towards the light
uniform vec4 lightAmbient, lightDiffuse, lightSpecular;
uniform vec4 materialAmbient, materialDiffuse, materialSpecular;
uniform float materialShininess;

varying vec4 color;

void main()
{
    vec4 p = modelViewMatrix * vec4(vertexPosition, 1.0);
    vec3 n = normalize(normalMatrix * vertexNormal);
    vec3 l = normalize(lightDirection);
    vec3 v = vec3(0.0, 0.0, 1.0); // MISTAKE: the eye is at the origin of eye space, not at infinity
    vec3 h = normalize(l + v);
    color = lightAmbient * materialAmbient
          + max(dot(n, l), 0.0) * lightDiffuse * materialDiffuse
          + pow(max(dot(n, h), 0.0), materialShininess) * lightSpecular * materialSpecular;
    color.a = 1.0;
    gl_Position = projectionMatrix * p;
}
