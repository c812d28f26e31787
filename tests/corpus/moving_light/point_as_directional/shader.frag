#version 330 core
// Reference fragment shader for the moving light: Blinn-Phong with a point light, per fragment.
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
    vec3 lpos = (view_matrix * light_position).xyz; // to eye space: the camera is not on the z axis
    vec3 n = normalize(enorm);                      // interpolation shortens the normal
    vec3 l = normalize(lpos);                       // a direction, whatever the position
    vec3 v = normalize(-epos);                      // fragment -> eye (the eye sits at the origin)
    vec3 h = normalize(l + v);

    vec4 ambient  = Ka * Ia;
    // clamped: when the light has moved behind the surface, l.n < 0 must not darken the ambient term
    vec4 diffuse  = max(Kd * dot(l, n) * Id, 0.0);
    // pow(x, y) is undefined for x < 0: clamp its base
    vec4 specular = Ks * Is * pow(max(dot(n, h), 0.0), shininess);

    fragColor = vec4((ambient + diffuse + specular).rgb, 1.0);
}
