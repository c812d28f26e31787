description: "GGX with α = roughness instead of roughness²"
expect: fail
family: brdf
hint: "looks like α = roughness: GGX takes α = roughness², the square of the material's perceptual roughness"
