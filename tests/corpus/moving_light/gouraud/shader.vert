#version 330 core
// Lighting evaluated per vertex (Gouraud shading) for the moving light; the fragment shader only
// interpolates the colour.

in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

out vec3 color;

void main()
{
    mat4 model_view = view_matrix * model_matrix;
    vec4 p = model_view * vec4(position, 1.0);
    vec3 epos = p.xyz;
    vec3 n = normalize(transpose(inverse(mat3(model_view))) * normal);
    vec3 l = normalize((view_matrix * light_position).xyz - epos);
    vec3 v = normalize(-epos);
    vec3 h = normalize(l + v);
    color = (Ka * Ia + max(Kd * dot(l, n) * Id, 0.0) + Ks * Is * pow(max(dot(n, h), 0.0), shininess)).rgb;
    gl_Position = projection_matrix * p;
}
