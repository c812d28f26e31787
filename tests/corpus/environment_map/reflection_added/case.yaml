description: "the reflection added to Blinn-Phong instead of mixed: phong + reflectivity * reflection"
expect: fail
family: reflection
hint: "looks like the reflection was added, not mixed: Blinn-Phong keeps the weight 1 - reflectivity, mix(blinn_phong, reflection, reflectivity)"
