description: "precision qualifiers, a struct, the normal matrix computed in the fragment shader"
expect: pass
