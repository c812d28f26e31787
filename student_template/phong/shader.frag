#version 330 core
// Fragment shader: Phong.
//   I = Ka*Ia + max(Kd*(l.n)*Id, 0) + Ks*Is*max(r.v, 0)^shininess,  r = reflect(-l, n)
// l: fragment -> light, v: fragment -> eye, n: unit normal, all in eye space.

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // light_position is in WORLD space; w = 0 directional, w = 1 point
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

void main()
{
    // TODO: bring the light into eye space (the camera is not always on the z axis).
    // TODO: n must be unit length again after interpolation.
    // TODO: l depends on the light's kind (w = 0 or w = 1).
    // TODO: v and the mirror direction r.
    // TODO: the ambient, diffuse and specular terms.

    fragColor = vec4((Ka * Ia).rgb, 1.0); // ambient only: replace with the full model
}
