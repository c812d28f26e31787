#version 330 core
// Fragment shader: Blinn-Phong summed over several lights.
//   I = sum over i < num_lights of  Ka*Ia[i] + max(Kd*(l_i.n)*Id[i], 0) + Ks*Is[i]*max(n.h_i, 0)^shininess

#define MAX_LIGHTS 8

in vec3 epos;
in vec3 enorm;

out vec4 fragColor;

uniform mat4 view_matrix;
uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS], Ia[MAX_LIGHTS], Id[MAX_LIGHTS], Is[MAX_LIGHTS]; // WORLD space positions
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

void main()
{
    vec3 color = vec3(0.0);
    // TODO: loop over the lights in use (num_lights, not MAX_LIGHTS); each may be directional (w = 0) or point (w = 1).
    // TODO: every light adds its own ambient term, and its own diffuse and specular terms.
    color += (Ka * Ia[0]).rgb; // the first light's ambient only: replace with the loop

    fragColor = vec4(color, 1.0);
}
