description: "precision qualifiers, a Light struct, a while loop, the normal matrix computed in the fragment shader"
expect: pass
