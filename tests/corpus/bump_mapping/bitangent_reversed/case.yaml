description: "the bitangent built as cross(T, N): the wrong way round everywhere"
expect: fail
family: tangent_space
hint: "looks like the bitangent points the wrong way: B = w·cross(N, T), with w the tangent's fourth component (-1 where the texture is mirrored)"
