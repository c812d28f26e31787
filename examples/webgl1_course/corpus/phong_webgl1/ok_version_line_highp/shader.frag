#version 100
precision highp float;

varying vec3 vTransformedNormal;
varying vec4 vPosition;

uniform vec3 uAmbientColor;
uniform vec3 uPointLightingLocation;
uniform vec3 uPointLightingDiffuseColor;
uniform vec3 uPointLightingSpecularColor;
uniform vec3 uMaterialColor;
uniform float uMaterialShininess;

void main() {
    vec3 n = normalize(vTransformedNormal);
    vec3 l = normalize(uPointLightingLocation - vPosition.xyz);
    vec3 e = normalize(-vPosition.xyz);
    vec3 r = 2.0 * dot(n, l) * n - l; // reflect(-l, n), written out
    vec3 lit = uMaterialColor * uAmbientColor;
    lit += uMaterialColor * uPointLightingDiffuseColor * max(dot(n, l), 0.0);
    lit += uPointLightingSpecularColor * pow(max(dot(r, e), 0.0), uMaterialShininess);
    gl_FragColor = vec4(lit, 1.0);
}
