description: "lighting computed per vertex and interpolated (Gouraud), the maps sampled per fragment"
expect: fail
family: model
hint: "looks like the lighting is computed per vertex and interpolated (Gouraud): compute it in the fragment shader"
