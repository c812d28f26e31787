#version 330 core
// Vertex shader: hand the fragment shader what it needs for per-fragment lighting.

in vec3 position;   // object space
in vec3 normal;     // object space

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 epos;      // eye-space position
out vec3 enorm;     // eye-space normal

void main()
{
    mat4 model_view = view_matrix * model_matrix;
    vec4 p = model_view * vec4(position, 1.0);
    epos = p.xyz;

    // TODO: models may be scaled non-uniformly. Which matrix keeps normals perpendicular
    //       to the surface? (mat3(model_view) is only right for rotations and uniform scale.)
    enorm = mat3(model_view) * normal;

    gl_Position = projection_matrix * p;
}
