#version 330 core
// The lecture's Blinn-Phong fragment shader, verbatim (the course's lecture notes,
// "Fragment Shader"). pow(dot(h,n), shininess) has a negative base on the dark side:
// undefined in GLSL; Mesa returns NaN and max() swallows it. grader stress must flag it.

// input from vertex shader
in vec4 epos;
in vec3 norm;

// the only output variable
out vec4 fragColor;

// uniform variables
uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // light
uniform vec4 Ka, Kd, Ks;                // material properties
uniform float shininess;

void main()
{
    // light position in the eye-space coordinate
    vec4 lpos = view_matrix*light_position;

    vec3 n = normalize(norm); // norm interpolated via rasterizer should be normalized again here
    vec3 p = epos.xyz;        // 3D position of this fragment
    vec3 l = normalize(lpos.xyz-(lpos.a==0.0?vec3(0):p)); // lpos.a==0 means directional light
    vec3 v = normalize(-p);    // eye-epos = vec3(0)-epos
    vec3 h = normalize(l+v);   // the halfway vector

    vec4 Ira = Ka*Ia;          // ambient reflection
    vec4 Ird = max(Kd*dot(l,n)*Id,0.0); // diffuse reflection
    vec4 Irs = max(Ks*pow(dot(h,n),shininess)*Is,0.0); // specular reflection

    fragColor = Ira + Ird + Irs;
}
