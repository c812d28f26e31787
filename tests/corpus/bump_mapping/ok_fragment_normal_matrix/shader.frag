#version 330 core
in vec3 obj_normal;
in vec4 obj_tangent;
in vec3 eye_position;
in vec2 uv;

out vec4 fragColor;

uniform mat4 model_matrix, view_matrix;
uniform vec4 light_position, Ia, Id, Is, Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D normal_map;

struct Basis { vec3 t; vec3 b; vec3 n; };

Basis basis(mat3 mv)
{
    Basis f;
    f.n = normalize(transpose(inverse(mv)) * obj_normal);
    vec3 t = mv * obj_tangent.xyz;
    f.t = normalize(t - dot(f.n, t) * f.n);
    f.b = obj_tangent.w * cross(f.n, f.t);
    return f;
}

void main()
{
    Basis f = basis(mat3(view_matrix * model_matrix));
    vec3 m = texture(normal_map, uv).rgb * 2.0 - 1.0;
    vec3 n = normalize(mat3(f.t, f.b, f.n) * m);
    vec4 lp = view_matrix * light_position;
    vec3 l = normalize(lp.w == 0.0 ? lp.xyz : lp.xyz - eye_position);
    vec3 v = normalize(-eye_position);
    vec3 h = normalize(l + v);
    vec3 ambient = Ka.rgb * Ia.rgb;
    vec3 diffuse = max(Kd.rgb * dot(l, n) * Id.rgb, 0.0);
    vec3 specular = Ks.rgb * Is.rgb * pow(max(dot(n, h), 0.0), shininess);
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
