#version 330 core
// Fragment shader: toon shading through a ramp texture.
//   R = texture(diffuse_ramp, vec2(max(l.n, 0), 0.5)).rgb   (the ramp's middle row)
//   I = Ka*Ia + Kd*Id*R + Ks*Is*step(0.5, max(n.h, 0)^shininess)
// l: fragment -> light, v: fragment -> eye, n: unit normal, h = normalize(l + v), all in eye space.
// The ramp is bound with nearest filtering and clamp to edge: texture() already gives exact bands.

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // light_position is in WORLD space; w = 0 directional, w = 1 point
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
uniform sampler2D diffuse_ramp;

void main()
{
    // TODO: bring the light into eye space, re-normalise n, compute l, v and h.
    // TODO: look the band colour up in the ramp, and add the hard highlight.

    fragColor = vec4((Ka * Ia).rgb, 1.0); // ambient only: replace with the full model
}
