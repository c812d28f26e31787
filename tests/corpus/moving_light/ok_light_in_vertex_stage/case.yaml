description: "the light brought to eye space in the vertex shader and handed on; l per fragment"
expect: pass
