description: "a loop to MAX_LIGHTS that breaks at num_lights, a helper per light, inversesqrt(), clamp()"
expect: pass
