description: "the reflection mixed into the ambient term only"
expect: fail
family: reflection
hint: "looks like the reflection was mixed into the ambient term only: mix the whole Blinn-Phong colour, mix(blinn_phong, reflection, reflectivity)"
