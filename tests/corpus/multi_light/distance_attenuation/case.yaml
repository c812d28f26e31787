description: "point lights attenuated by 1/d² (not part of the assignment's model)"
expect: fail
family: model
hint: "looks like the point lights are attenuated with distance: the assignment's model has no attenuation"
