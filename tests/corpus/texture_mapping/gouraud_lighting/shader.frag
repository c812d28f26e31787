#version 330 core
// Mistake: Gouraud lighting (per vertex) with the textures applied per fragment, as fixed-function GL did.

in vec2 uv;
in vec3 lit;
in vec3 shine;

out vec4 fragColor;

uniform sampler2D diffuse_map;
uniform sampler2D specular_map;

void main()
{
    fragColor = vec4(lit * texture(diffuse_map, uv).rgb + shine * texture(specular_map, uv).rgb, 1.0);
}
