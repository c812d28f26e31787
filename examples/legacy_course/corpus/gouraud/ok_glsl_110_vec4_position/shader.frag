#version 110

varying vec4 color;

void main()
{
    gl_FragData[0] = color;
}
