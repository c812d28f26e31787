#version 330 core
in vec3 position;
in vec3 normal;
in vec2 texcoord;
in vec4 tangent;

uniform mat4 model_matrix;
uniform mat4 view_matrix;
uniform mat4 projection_matrix;

out vec3 p_eye;
out vec3 n_eye;
out vec3 t_eye;
out float handedness;
out vec2 st;

void main()
{
    mat4 mv = view_matrix * model_matrix;
    mat3 linear = mat3(mv);
    p_eye = vec3(mv * vec4(position, 1.0));
    n_eye = transpose(inverse(linear)) * normal;
    t_eye = linear * tangent.xyz;
    handedness = tangent.w;
    st = texcoord;
    gl_Position = projection_matrix * vec4(p_eye, 1.0);
}
