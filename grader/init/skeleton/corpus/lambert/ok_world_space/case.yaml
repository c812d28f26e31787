description: "lights in world space (the light moved back by the inverse view matrix): the same picture"
expect: pass
