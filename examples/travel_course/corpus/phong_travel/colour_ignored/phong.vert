#version 330 core
// Reference vertex shader: eye-space position and normal, and the vertex's own colour passed on.

in vec3 position;
in vec3 normal;
in vec4 color;

uniform mat4 modelViewMatrix;
uniform mat4 projectionMatrix;
uniform mat3 normalMatrix; // inverse transpose of mat3(modelViewMatrix), computed by the host

out vec3 eyePosition;
out vec3 eyeNormal;
out vec4 albedo;

void main()
{
    vec4 p = modelViewMatrix * vec4(position, 1.0);
    eyePosition = p.xyz;
    eyeNormal = normalMatrix * normal;
    albedo = color;
    gl_Position = projectionMatrix * p;
}
