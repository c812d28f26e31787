#version 330 core
// Precision qualifiers, structs, and the normal matrix computed per fragment.
precision highp float;

in vec3 opos;
in vec3 onorm;

out vec4 fragColor;

uniform mat4 model_matrix, view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

struct Surface { vec3 p; vec3 n; };
struct EyeLight { vec3 dir; vec3 ambient; vec3 diffuse; vec3 specular; };

EyeLight eye_light(Surface sf)
{
    vec4 p = view_matrix * light_position;
    vec3 d = p.w == 0.0 ? p.xyz : p.xyz - sf.p;
    return EyeLight(normalize(d), Ia.rgb, Id.rgb, Is.rgb);
}

void main()
{
    mat4 mv = view_matrix * model_matrix;
    mat3 normal_matrix = transpose(inverse(mat3(mv)));
    Surface sf = Surface((mv * vec4(opos, 1.0)).xyz, normalize(normal_matrix * onorm));
    EyeLight L = eye_light(sf);
    highp vec3 v = normalize(-sf.p);
    vec3 h = normalize(L.dir + v);
    float s = max(dot(h, sf.n), 0.0);
    vec3 c = Ka.rgb * L.ambient + Kd.rgb * L.diffuse * max(dot(sf.n, L.dir), 0.0)
           + Ks.rgb * L.specular * pow(s, shininess);
    fragColor = vec4(c, 1.0);
}
