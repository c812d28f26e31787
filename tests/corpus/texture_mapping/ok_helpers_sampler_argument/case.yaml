description: "helper functions (one taking a sampler2D), inversesqrt(), clamp(), the albedo factored out of ambient and diffuse"
expect: pass
