#version 300 es
// Reference vertex shader (WebGL 2): eye-space position and normal.

in vec3 a_position;
in vec3 a_normal;

uniform mat4 u_model, u_view, u_proj;
uniform mat3 u_nmat; // inverse transpose of mat3(u_view * u_model), computed by the host

out vec3 v_position;
out vec3 v_normal;

void main()
{
    vec4 p = u_view * u_model * vec4(a_position, 1.0);
    v_position = p.xyz;
    v_normal = u_nmat * a_normal;
    gl_Position = u_proj * p;
}
