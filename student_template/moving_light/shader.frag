#version 330 core
// Fragment shader: Blinn-Phong with a point light that moves.
//   I = Ka*Ia + max(Kd*(l.n)*Id, 0) + Ks*Is*max(n.h, 0)^shininess,  h = normalize(l + v)
// l: fragment -> light, v: fragment -> eye, n: unit normal, all in eye space.
//
// Every scene is an animation: the host program moves the light around the object and draws
// one frame per position, uploading that frame's light_position before drawing it. Nothing in
// this shader needs to know about time: read light_position, wherever it is this frame.

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // light_position: this frame's, in WORLD space, w = 1 (a point light)
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

void main()
{
    // TODO: bring this frame's light into eye space (the camera is not on the z axis).
    // TODO: n must be unit length again after interpolation.
    // TODO: l, from the fragment to the light; v and h.
    // TODO: the ambient, diffuse and specular terms (the light may be behind the surface).

    fragColor = vec4((Ka * Ia).rgb, 1.0); // ambient only: replace with the full model
}
