description: "#version 110, a vec4 position, the diffuse term under an if, written to gl_FragData[0]: the same picture"
expect: pass
