description: "mix()'s arguments swapped: reflectivity weighs Blinn-Phong"
expect: fail
family: reflection
hint: "looks like the mix's weights are the wrong way round: mix(blinn_phong, reflection, reflectivity) gives the reflection the weight reflectivity"
