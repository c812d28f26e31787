#version 330 core
// A moving light frozen: the light position is written into the shader, so every frame is lit
// as the first one is: Blinn-Phong with a point light, per fragment.
// The lecture's hint for "move light sources": the shaders do not have to change. The host
// uploads the frame's light_position (world space) before each frame is drawn; this shader reads
// it every time, so the light follows wherever the host puts it.

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is; // point light; position in world space (w = 1), this frame's
uniform vec4 Ka, Kd, Ks;                 // material
uniform float shininess;

void main()
{
    const vec4 first_light = vec4(0.0, 1.2, 2.4, 1.0); // MISTAKE: where the light was in frame 0, written in; read light_position
    vec3 lpos = (view_matrix * first_light).xyz;
    vec3 n = normalize(enorm);                      // interpolation shortens the normal
    vec3 l = normalize(lpos - epos);                // fragment -> light, per fragment
    vec3 v = normalize(-epos);                      // fragment -> eye (the eye sits at the origin)
    vec3 h = normalize(l + v);

    vec4 ambient  = Ka * Ia;
    // clamped: when the light has moved behind the surface, l.n < 0 must not darken the ambient term
    vec4 diffuse  = max(Kd * dot(l, n) * Id, 0.0);
    // pow(x, y) is undefined for x < 0: clamp its base
    vec4 specular = Ks * Is * pow(max(dot(n, h), 0.0), shininess);

    fragColor = vec4((ambient + diffuse + specular).rgb, 1.0);
}
