#version 330 core
// Vertex shader: world-space position and normal (the cube map is indexed by world-space directions).

in vec3 position;   // object space
in vec3 normal;     // object space

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 wpos;      // world-space position
out vec3 wnorm;     // world-space normal

void main()
{
    vec4 p = model_matrix * vec4(position, 1.0);
    wpos = p.xyz;

    // TODO: models may be scaled non-uniformly. Which matrix keeps normals perpendicular to the
    //       surface? (mat3(model_matrix) is only right for rotations and uniform scale.)
    wnorm = mat3(model_matrix) * normal;

    gl_Position = projection_matrix * view_matrix * p;
}
