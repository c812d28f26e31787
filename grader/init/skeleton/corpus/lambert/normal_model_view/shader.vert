#version 330 core
// Reference vertex shader: eye-space position and normal for per-fragment lighting.

in vec3 a_position;
in vec3 a_normal;

uniform mat4 u_model, u_view, u_projection;

out vec3 v_position; // eye space
out vec3 v_normal;   // eye space, not unit length after interpolation

void main()
{
    mat4 model_view = u_view * u_model;
    vec4 p = model_view * vec4(a_position, 1.0);
    v_position = p.xyz;
    v_normal = mat3(model_view) * a_normal; // the mistake: not the inverse transpose
    gl_Position = u_projection * p;
}
