#version 330 core
// Reference vertex shader: eye-space position, normal and tangent for per-fragment normal mapping.

in vec3 position;
in vec3 normal;
in vec2 texcoord;
in vec4 tangent;    // xyz: along increasing u (object space); w = +1 or -1, the bitangent's sign

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 epos;      // eye-space position
out vec3 enorm;     // eye-space normal (not unit length after interpolation)
out vec4 etangent;  // eye-space tangent (xyz, not unit length after interpolation) and the sign w
out vec2 uv;

void main()
{
    mat4 model_view = view_matrix * model_matrix;
    vec4 p = model_view * vec4(position, 1.0);
    epos = p.xyz;
    // the normal by the inverse transpose (it stays perpendicular under non-uniform scale);
    // the tangent lies in the surface, like the difference of two positions: the model-view itself
    enorm = transpose(inverse(mat3(model_view))) * normal;
    etangent = vec4(mat3(model_view) * tangent.xyz, tangent.w);
    uv = texcoord;
    gl_Position = projection_matrix * p;
}
