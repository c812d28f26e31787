#version 330 core
// Reference vertex shader: eye-space position and normal for per-fragment lighting.

in vec3 position;
in vec3 normal;

uniform mat4 model_matrix, view_matrix, projection_matrix;
uniform int num_lights;
uniform vec4 light_position[4];
uniform vec3 attenuation[4];

out vec3 epos;  // eye-space position of the vertex
out vec3 enorm; // eye-space normal (not unit length after interpolation)
out vec4 vatt;  // attenuation of each light, per vertex

void main()
{
    mat4 model_view = view_matrix * model_matrix;
    vec4 p = model_view * vec4(position, 1.0);
    epos = p.xyz;
    // the inverse transpose keeps normals perpendicular under non-uniform scaling
    enorm = transpose(inverse(mat3(model_view))) * normal;
    for (int i = 0; i < 4; ++i)
    {
        float d = length((view_matrix * light_position[i]).xyz - p.xyz);
        vatt[i] = i < num_lights ? 1.0 / (attenuation[i].x + attenuation[i].y * d + attenuation[i].z * d * d) : 0.0;
    }
    gl_Position = projection_matrix * p;
}
