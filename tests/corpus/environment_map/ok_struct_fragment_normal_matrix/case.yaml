description: "object-space position and normal passed on; the model's normal matrix and the world-space vectors built in the fragment shader, with a struct"
expect: pass
