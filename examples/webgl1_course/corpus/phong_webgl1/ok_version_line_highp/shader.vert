#version 100
// With its #version line, highp throughout, the normal matrix applied in the fragment shader's place: the same picture.
precision highp float;

attribute vec3 aVertexPosition;
attribute vec3 aVertexNormal;

uniform mat4 uMVMatrix;
uniform mat4 uPMatrix;
uniform mat3 uNMatrix;

varying vec3 vTransformedNormal;
varying vec4 vPosition;

void main() {
    vec4 eye = uMVMatrix * vec4(aVertexPosition, 1.0);
    vPosition = eye;
    vTransformedNormal = uNMatrix * aVertexNormal;
    gl_Position = uPMatrix * eye;
}
