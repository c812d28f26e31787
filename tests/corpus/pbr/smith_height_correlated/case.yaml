description: "the height-correlated Smith-GGX visibility instead of the separable Smith-Schlick G the handout prescribes"
expect: fail
family: brdf
hint: "looks like another geometry term: this course's G is the separable Smith-Schlick G1(n·l)·G1(n·v) with k = (roughness + 1)² / 8"
