#version 330 core
// Corpus case: pow(abs(n·h), shininess): abs() silences the NaN of a negative base but lights the rim when the light is behind

in vec3 epos;
in vec3 enorm;
in vec2 uv;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D diffuse_map;   // sRGB where the scene says so: GL has already decoded it to linear
uniform sampler2D specular_map;  // linear data

void main()
{
    // sample per fragment, with the interpolated uv, so texture detail finer than the mesh survives
    vec3 D = texture(diffuse_map, uv).rgb;
    vec3 S = texture(specular_map, uv).rgb;

    vec4 lpos = view_matrix * light_position;
    vec3 n = normalize(enorm);
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = normalize(-epos);
    vec3 h = normalize(l + v);

    vec3 ambient = Ka.rgb * Ia.rgb * D;
    vec3 diffuse = max(Kd.rgb * D * dot(l, n) * Id.rgb, 0.0);
    vec3 specular = Ks.rgb * S * Is.rgb * pow(abs(dot(n, h)), shininess);
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
