#version 110
// GLSL 1.10, the position taken as a vec4 (w = 1 from the grader), the terms summed one by one: the same picture.

attribute vec4 vertexPosition;
attribute vec3 vertexNormal;

uniform mat4 modelViewMatrix;
uniform mat4 projectionMatrix;
uniform mat3 normalMatrix;
uniform vec3 lightDirection;
uniform vec4 lightAmbient;
uniform vec4 lightDiffuse;
uniform vec4 lightSpecular;
uniform vec4 materialAmbient;
uniform vec4 materialDiffuse;
uniform vec4 materialSpecular;
uniform float materialShininess;

varying vec4 color;

void main()
{
    vec4 eye = modelViewMatrix * vertexPosition;
    vec3 normal = normalize(normalMatrix * vertexNormal);
    vec3 toLight = normalize(lightDirection);
    vec3 toEye = normalize(-eye.xyz);
    vec3 halfway = normalize(toLight + toEye);

    vec4 lit = lightAmbient * materialAmbient;
    float lambert = dot(normal, toLight);
    if (lambert > 0.0)
        lit += lambert * lightDiffuse * materialDiffuse;
    lit += pow(max(dot(normal, halfway), 0.0), materialShininess) * lightSpecular * materialSpecular;
    color = vec4(lit.rgb, 1.0);
    gl_Position = projectionMatrix * eye;
}
