#version 120
// Reference fragment shader (GLSL 1.20): the colour lit per vertex, as the rasteriser interpolated it.

varying vec4 color;

void main()
{
    gl_FragColor = color;
}
