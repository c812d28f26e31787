// Reference vertex shader (WebGL 1, GLSL ES 1.00: no #version line): eye-space position and normal.
attribute vec3 aVertexPosition;
attribute vec3 aVertexNormal;

uniform mat4 uMVMatrix;
uniform mat4 uPMatrix;
uniform mat3 uNMatrix; // inverse transpose of the upper 3x3 of uMVMatrix, computed by the host

varying vec3 vTransformedNormal;
varying vec4 vPosition;

void main(void) {
    vPosition = uMVMatrix * vec4(aVertexPosition, 1.0);
    vTransformedNormal = uNMatrix * aVertexNormal;
    gl_Position = uPMatrix * vPosition;
}
