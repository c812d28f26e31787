description: "Smith-Schlick with image-based lighting's k = α/2 instead of (roughness + 1)²/8"
expect: fail
family: brdf
hint: "looks like G uses image-based lighting's k = α/2: for a light (direct lighting) k = (roughness + 1)² / 8"
