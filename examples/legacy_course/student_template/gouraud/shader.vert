#version 120
// Gouraud shading. It compiles and renders the ambient term only: add the diffuse and specular terms.

attribute vec3 vertexPosition;
attribute vec3 vertexNormal;

uniform mat4 modelViewMatrix;
uniform mat4 projectionMatrix;
uniform mat3 normalMatrix;
uniform vec3 lightDirection;  // eye space, towards the light
uniform vec4 lightAmbient, lightDiffuse, lightSpecular;
uniform vec4 materialAmbient, materialDiffuse, materialSpecular;
uniform float materialShininess;

varying vec4 color;

void main()
{
    vec4 p = modelViewMatrix * vec4(vertexPosition, 1.0);
    // TODO: n = normalize(normalMatrix * vertexNormal), l = normalize(lightDirection), v towards the eye,
    // h = normalize(l + v); add max(n·l, 0)·lightDiffuse·materialDiffuse and the specular term
    color = lightAmbient * materialAmbient;
    color.a = 1.0;
    gl_Position = projectionMatrix * p;
}
