description: "v fixed to (0, 0, 1) instead of the direction from the fragment to the eye"
expect: fail
family: space
hint: "looks like v is a constant (0, 0, 1): it must point from each fragment to the eye, normalize(-epos)"
