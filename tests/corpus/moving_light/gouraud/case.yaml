description: "lighting evaluated per vertex (Gouraud) instead of per fragment"
expect: fail
family: model
hint: "looks like the lighting is computed per vertex and interpolated (Gouraud): compute it in the fragment shader"
