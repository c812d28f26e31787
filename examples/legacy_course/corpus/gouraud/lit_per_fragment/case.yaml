description: "Blinn-Phong evaluated per fragment (Phong shading) instead of per vertex"
expect: fail
family: model
hint: "looks like the lighting is computed per fragment: Gouraud shading lights each vertex and interpolates the colour"
