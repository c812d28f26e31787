#version 120
// Lit per fragment (Phong shading) instead of per vertex (Gouraud shading).

attribute vec3 vertexPosition;
attribute vec3 vertexNormal;

uniform mat4 modelViewMatrix;
uniform mat4 projectionMatrix;
uniform mat3 normalMatrix;

varying vec3 position;
varying vec3 normal;

void main()
{
    vec4 p = modelViewMatrix * vec4(vertexPosition, 1.0);
    position = p.xyz;
    normal = normalMatrix * vertexNormal;
    gl_Position = projectionMatrix * p;
}
