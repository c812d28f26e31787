#version 330 core
in vec3 position;
in vec3 normal;
in vec3 color; // the grader's RGBA colour, its alpha dropped

uniform mat4 modelViewMatrix;
uniform mat4 projectionMatrix;
uniform mat3 normalMatrix;

out vec3 eyePosition;
out vec3 eyeNormal;
out vec4 albedo;

void main()
{
    eyePosition = (modelViewMatrix * vec4(position, 1.0)).xyz;
    eyeNormal = normalMatrix * normal;
    albedo = vec4(color, 1.0);
    gl_Position = projectionMatrix * vec4(eyePosition, 1.0);
}
