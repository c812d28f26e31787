description: "the vertex shader declares uv but never writes it: every fragment reads one undefined (on llvmpipe: zero) uv"
expect: fail
family: texture
hint: "looks like the texture coordinates never reach the fragment shader: write uv = texcoord in the vertex shader"
