#version 330 core
in vec3 eyePosition;
in vec3 eyeNormal;
in vec4 albedo;

uniform vec3 lightTravel, lightColor, ambient, specular;
uniform float shininess;

out vec4 fragColor;

void main()
{
    vec3 n = normalize(eyeNormal);
    float spec = pow(max(dot(reflect(lightTravel, n), normalize(-eyePosition)), 0.0), shininess);
    fragColor = vec4(albedo.rgb * (ambient + max(dot(n, -lightTravel), 0.0) * lightColor) + spec * lightColor * specular, 1.0);
}
