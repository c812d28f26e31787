#version 330 core
// Fragment shader: cel (toon) shading.
//   diffuse band:  floor(max(l.n, 0) * cel_levels) / cel_levels
//   highlight:     step(0.5, max(n.h, 0)^shininess)
//   I = Ka*Ia + Kd*Id*band + Ks*Is*highlight
// l: fragment -> light, v: fragment -> eye, n: unit normal, h = normalize(l + v), all in eye space.

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // light_position is in WORLD space; w = 0 directional, w = 1 point
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform int cel_levels;

void main()
{
    // TODO: bring the light into eye space, re-normalise n, compute l, v and h.
    // TODO: the diffuse band (careful: cel_levels is an int) and the hard highlight.

    fragColor = vec4((Ka * Ia).rgb, 1.0); // ambient only: replace with the full model
}
