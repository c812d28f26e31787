#version 330 core
// Vertex shader: hand the fragment shader what it needs to build the TBN basis per fragment.

in vec3 position;   // object space
in vec3 normal;     // object space
in vec2 texcoord;   // (u, v): where to read the normal map
in vec4 tangent;    // xyz: the direction of increasing u (object space); w = +1 or -1, the bitangent's sign

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 epos;      // eye-space position
out vec3 enorm;     // eye-space normal
out vec4 etangent;  // eye-space tangent (xyz) and its sign (w)
out vec2 uv;

void main()
{
    mat4 model_view = view_matrix * model_matrix;
    vec4 p = model_view * vec4(position, 1.0);
    epos = p.xyz;
    enorm = transpose(inverse(mat3(model_view))) * normal;  // as in the Blinn-Phong assignment

    // TODO: the tangent is still in object space. Which matrix moves a direction that lies IN the
    //       surface to eye space? (It is not the normal's matrix: the two differ under non-uniform scale.)
    etangent = tangent;

    uv = texcoord;
    gl_Position = projection_matrix * p;
}
