#version 120
// The colour the vertex shader lit, as the rasteriser interpolated it: nothing to change here.

varying vec4 color;

void main()
{
    gl_FragColor = color;
}
