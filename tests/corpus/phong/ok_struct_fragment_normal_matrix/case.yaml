description: "precision qualifiers, structs, the normal matrix computed in the fragment shader"
expect: pass
