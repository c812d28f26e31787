description: "the ambient intensities summed first, Ka·ΣIa[i], then diffuse and specular per light"
expect: pass
