#version 330 core
in vec3 position;
in vec3 normal;
in vec2 texcoord;
in vec4 tangent;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 obj_normal;
out vec4 obj_tangent;
out vec3 eye_position;
out vec2 uv;

void main()
{
    vec4 p = view_matrix * model_matrix * vec4(position, 1.0);
    eye_position = p.xyz;
    obj_normal = normal;
    obj_tangent = tangent;
    uv = texcoord;
    gl_Position = projection_matrix * p;
}
