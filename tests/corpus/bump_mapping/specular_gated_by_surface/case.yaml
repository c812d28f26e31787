description: "the specular zeroed where the light is behind the mesh's own normal (l·N <= 0, N interpolated) instead of the mapped n: the bumps lose their highlights past the object's terminator. Not an accepted variant: a gate on N cuts a lit bump's highlight in a hard line, so the render jumps where the light grazes the surface (grader stress: a light moved by a relative 1e-5 changes 120 pixels by more than 0.1)"
expect: fail
family: model
hint: "looks like the specular is switched off with the mesh's own normal (l·N <= 0): gate it with the mapped normal n, if at all (the model leaves it ungated)"
