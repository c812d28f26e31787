// Reference fragment shader (WebGL 1, GLSL ES 1.00: no #version line): Phong with a point light in eye space.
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
    vec3 lightDirection = normalize(uPointLightingLocation - vPosition.xyz);
    vec3 normal = normalize(vTransformedNormal);
    vec3 eyeDirection = normalize(-vPosition.xyz);
    vec3 reflectionDirection = reflect(-lightDirection, normal);

    float diffuseLightWeighting = max(dot(normal, lightDirection), 0.0);
    float specularLightWeighting = pow(max(dot(reflectionDirection, eyeDirection), 0.0), uMaterialShininess);

    vec3 color = uMaterialColor * (uAmbientColor + diffuseLightWeighting * uPointLightingDiffuseColor)
               + specularLightWeighting * uPointLightingSpecularColor;
    gl_FragColor = vec4(color, 1.0);
}
