#version 330 core
// Blinn-Phong in eye space, as in the lecture; the reflected ray moved back to world space for the lookup.

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform float reflectivity;
uniform samplerCube env_map;

void main()
{
    vec4 lpos = view_matrix * light_position;
    vec3 n = normalize(enorm);
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 v = normalize(-epos);
    vec3 h = normalize(l + v);

    vec4 ambient  = Ka * Ia;
    vec4 diffuse  = max(Kd * dot(l, n) * Id, 0.0);
    vec4 specular = Ks * Is * pow(max(dot(n, h), 0.0), shininess);
    vec3 phong = (ambient + diffuse + specular).rgb;

    // the cube map is indexed by world directions: undo the view's rotation (orthonormal, so its
    // inverse is its transpose); directions ignore the translation
    vec3 r = transpose(mat3(view_matrix)) * reflect(-v, n);
    vec3 reflection = texture(env_map, r).rgb;
    fragColor = vec4(mix(phong, reflection, reflectivity), 1.0);
}
