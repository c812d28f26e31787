#version 330 core
// Corpus case: the accepted gated variant written with mix() and step(): no highlight where l·n <= 0

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // point light; position in world space (w = 1), this frame's
uniform vec4 Ka, Kd, Ks;                 // material
uniform float shininess;

void main()
{
    vec3 lpos = (view_matrix * light_position).xyz; // to eye space: the camera is not on the z axis
    vec3 n = normalize(enorm);                      // interpolation shortens the normal
    vec3 l = normalize(lpos - epos);                // fragment -> light, per fragment
    vec3 v = normalize(-epos);                      // fragment -> eye (the eye sits at the origin)
    vec3 h = normalize(l + v);

    vec4 ambient  = Ka * Ia;
    // clamped: when the light has moved behind the surface, l.n < 0 must not darken the ambient term
    vec4 diffuse  = max(Kd * dot(l, n) * Id, 0.0);
    // pow(x, y) is undefined for x < 0: clamp its base
    vec4 specular = mix(vec4(0.0), Ks * Is * pow(max(dot(n, h), 0.0), shininess), step(1e-7, dot(l, n)));

    fragColor = vec4((ambient + diffuse + specular).rgb, 1.0);
}
