description: "the Reinhard tone map applied twice"
expect: fail
family: tone_map
hint: "looks like the tone map was applied twice: c / (1 + c) once, then the gamma encoding"
