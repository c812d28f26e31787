description: "v computed as if the eye were at the origin (true in eye space only), in world space"
expect: fail
family: space
hint: "looks like v points to the world's origin: in world space the eye is at camera_position, v = normalize(camera_position - wpos)"
