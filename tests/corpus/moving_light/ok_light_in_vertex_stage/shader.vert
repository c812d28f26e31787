#version 330 core
// The light's eye-space position is computed once per vertex (it is the same for all of them) and
// handed on; the fragment shader computes l per fragment from it.

in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;
uniform vec4 light_position;

out vec3 epos;
out vec3 enorm;
flat out vec3 light_eye;

void main()
{
    mat4 mv = view_matrix * model_matrix;
    vec4 p = mv * vec4(position, 1.0);
    epos = p.xyz;
    enorm = inverse(transpose(mat3(mv))) * normal;
    light_eye = vec3(view_matrix * light_position);
    gl_Position = projection_matrix * p;
}
