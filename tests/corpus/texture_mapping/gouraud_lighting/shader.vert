#version 330 core
// Reference vertex shader: eye-space position and normal for per-fragment lighting, and the
// texture coordinates passed on to the fragment shader (interpolated there, sampled there).

in vec3 position;
in vec3 normal;
in vec2 texcoord;

uniform mat4 model_matrix, view_matrix, projection_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

out vec3 epos;  // eye-space position of the vertex
out vec3 enorm; // eye-space normal (not unit length after interpolation)
out vec2 uv;    // texture coordinates, unchanged
out vec3 lit;   // ambient + diffuse light, per vertex (the mistake)
out vec3 shine; // specular light, per vertex

void main()
{
    mat4 model_view = view_matrix * model_matrix;
    vec4 p = model_view * vec4(position, 1.0);
    epos = p.xyz;
    // the inverse transpose keeps normals perpendicular under non-uniform scaling
    enorm = transpose(inverse(mat3(model_view))) * normal;
    uv = texcoord;
    vec4 lpos = view_matrix * light_position;
    vec3 n = normalize(enorm);
    vec3 l = lpos.w == 0.0 ? normalize(lpos.xyz) : normalize(lpos.xyz - epos);
    vec3 h = normalize(l + normalize(-epos));
    lit = Ka.rgb * Ia.rgb + max(Kd.rgb * dot(l, n) * Id.rgb, 0.0);
    shine = Ks.rgb * Is.rgb * pow(max(dot(n, h), 0.0), shininess);
    gl_Position = projection_matrix * p;
}
