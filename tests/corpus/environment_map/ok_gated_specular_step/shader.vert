#version 330 core
// Reference vertex shader: world-space position and normal (the cube map is indexed by world directions).

in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;

out vec3 wpos;   // world-space position
out vec3 wnorm;  // world-space normal (not unit length after interpolation)

void main()
{
    vec4 p = model_matrix * vec4(position, 1.0);
    wpos = p.xyz;
    // the inverse transpose keeps normals perpendicular under non-uniform scaling
    wnorm = transpose(inverse(mat3(model_matrix))) * normal;
    gl_Position = projection_matrix * view_matrix * p;
}
