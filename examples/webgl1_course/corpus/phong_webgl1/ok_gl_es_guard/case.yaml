description: "the default precision under #ifdef GL_ES (the WebGL 1 idiom): the same picture"
expect: pass
