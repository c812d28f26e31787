// Phong lighting (WebGL 1). It compiles and renders the ambient term only: add diffuse and specular.
precision mediump float;

varying vec3 vTransformedNormal;
varying vec4 vPosition;

uniform vec3 uAmbientColor;
uniform vec3 uPointLightingLocation;
uniform vec3 uPointLightingDiffuseColor;
uniform vec3 uPointLightingSpecularColor;
uniform vec3 uMaterialColor;
uniform float uMaterialShininess;

void main(void) {
    // TODO: the diffuse term max(n·l, 0)·uPointLightingDiffuseColor (l from the fragment to
    // uPointLightingLocation) and the specular term max(r·e, 0)^uMaterialShininess·uPointLightingSpecularColor,
    // r = reflect(-l, n), e from the fragment to the eye
    gl_FragColor = vec4(uMaterialColor * uAmbientColor, 1.0);
}
