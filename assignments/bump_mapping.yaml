# Normal mapping: Blinn-Phong with the normal read from a tangent-space normal map (the lecture's
# texmaterial_t bump texture). Every scene is designed to make one family of mistakes visible
# (docs/accuracy.md has the mistake corpus and the margins each threshold was chosen from).
assignment: bump_mapping
title: Normal mapping
lighting_model: bump_mapping
order: 7
summary: >
  Light each fragment with Blinn-Phong as in the first assignment, but with the normal taken from a tangent-space
  normal map: read the texel at the fragment's texture coordinates, remap it from [0, 1] to [-1, 1], and carry it to
  eye space with the fragment's TBN basis. Build the basis per fragment from the interpolated normal N and tangent t:
  normalise N, make t perpendicular to N again and normalise it (Gram-Schmidt), then B = w·cross(N, T) with w the
  tangent's fourth component (w = -1 where the texture is mirrored). The tangent lies in the surface, so it is moved
  to eye space like positions are (mat3 of the model-view matrix); the normal by the inverse transpose as before.
  Every term uses the mapped normal n, the specular's gate too if you write one: switching the highlight off where
  the mesh's own normal faces away from the light (l·N ≤ 0) cuts lit bumps in a hard line and is not accepted.

# The GLSL names the grader binds (docs/assignments.md): the lecture's interface plus the mesh's texture
# coordinates and tangents and the normal map.
interface:
  glsl: ["330 core"]
  attributes: {position: position, normal: normal, texcoord: texcoord, tangent: tangent}
  uniforms:
    model_matrix: {type: mat4, value: model_matrix}
    view_matrix: {type: mat4, value: view_matrix}
    projection_matrix: {type: mat4, value: projection_matrix}
    light_position: {type: vec4, value: light.position}
    Ia: {type: vec4, value: light.Ia}
    Id: {type: vec4, value: light.Id}
    Is: {type: vec4, value: light.Is}
    Ka: {type: vec4, value: material.Ka}
    Kd: {type: vec4, value: material.Kd}
    Ks: {type: vec4, value: material.Ks}
    shininess: {type: float, value: material.shininess}
    normal_map:
      type: sampler2D
      value: textures.normal_map
      doc: "the tangent-space normal map: RGB = n·0.5 + 0.5 with x along +u (T), y along +v (B), z along N"

# The normal maps (docs/assignments.md, "Textures"; made by scripts/make_textures.py, which says why each
# looks as it does): bilinear, no mipmaps, and every scene magnifies them, so what a texel holds is what a
# fragment sees. The default is smooth round domes, 16 around by 8 from pole to pole (round on a UV
# sphere): each light direction lights another side of them.
textures:
  normal_map: {file: textures/bump_mapping/domes_sphere.png, filter: linear, wrap: repeat}

# accepted variants of the model solution (reference/solutions/bump_mapping/variants/NAME/): a scene passes
# when the render matches the model's reference or a variant's (docs/assignments.md, "Accepted variants")
variants:
  gated_specular: "the specular term zeroed where the light is behind the perturbed surface (l·n ≤ 0, n the normal read from the map). The model leaves it ungated: with max(n·h, 0) alone a thin highlight can remain where l·n < 0."

defaults:
  resolution: [256, 256]
  points: 1
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  # Calibrated (grader calibrate; docs/accuracy.md, "Normal and environment maps"): the corpus's 5 correct
  # variants fail 0.00 % of pixels (SSIM 1.0000; the gated one matches the gated_specular variant's references);
  # the weakest of its 23 mistakes fails 4.42 % at its strongest scene (specular_gated_by_surface,
  # light_from_behind_domes); the next weakest 12.73 % (no_gram_schmidt, smooth_cube_ripples).
  # Under python -m grader.robustness (+-0.5 px jitter, MSAA, fp16) correct shaders stay at <= 0.34 % failing and
  # SSIM >= 0.934 against the references they match, inside half the limit and 0.02 above the floor.
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}
  partial_credit: {max_failing_fraction: 0.04, fraction: 0.5}

scenes:
  - name: rotated_camera_domes
    tests: "A rotated sphere of domes seen by a camera far off the z axis, lit from the side: shows whether the light and the tangent are moved to eye space and whether the map's x and y follow T and B."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {rotate: [{axis: [0, 0, 1], degrees: 30}, {axis: [0, 1, 0], degrees: 40}]}
    camera: {eye: [2.6, 1.9, 1.8]}
    light: {position: [-0.4, 2.0, 1.6, 0.0], Ia: [0.25, 0.25, 0.25], Id: [0.9, 0.9, 0.85], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.15, 0.25, 0.6], Kd: [0.75, 0.4, 0.25], Ks: [0.5, 0.7, 0.5], shininess: 24}

  - name: smooth_cube_ripples
    tests: "A cube whose corner normals are shared, with ripples across every face: the interpolated normal is short and the interpolated tangent leans out of the surface, so the basis must be normalised and made orthogonal again (Gram-Schmidt) per fragment."
    points: 2
    mesh: {kind: cube, size: 1.5}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}, {axis: [1, 0, 0], degrees: 25}]}
    light: {position: [0.6, 0.9, 1.0, 0.0], Ia: [0.3, 0.3, 0.3], Id: [0.9, 0.9, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.3, 0.3, 0.25], Kd: [0.8, 0.45, 0.6], Ks: [0.6, 0.6, 0.6], shininess: 30}
    textures:
      normal_map: {file: textures/bump_mapping/ripples_normal.png, filter: linear, wrap: repeat}

  - name: torus_mirrored_bitangent
    tests: "A torus, whose texture runs the other way round its tube (the tangent's w is -1 everywhere), under a point light: shows whether the bitangent takes the tangent's sign w."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model: {rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 15}]}
    camera: {eye: [0.6, 1.6, 3.9]}
    light: {position: [-1.2, 1.6, 2.2, 1.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.8], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.3, 0.15, 0.1], Kd: [0.3, 0.7, 0.35], Ks: [0.6, 0.6, 0.8], shininess: 40}
    textures:
      normal_map: {file: textures/bump_mapping/domes_torus.png, filter: linear, wrap: repeat}

  - name: squashed_sphere
    tests: "A sphere squashed non-uniformly: shows whether the normal is moved by the inverse transpose of the model-view matrix and the tangent by the model-view matrix itself (they differ under non-uniform scale)."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model:
      rotate: [{axis: [0, 1, 0], degrees: -30}, {axis: [0, 0, 1], degrees: 45}]
      scale: [1.8, 0.6, 1.0]
    camera: {eye: [0.9, -0.1, 3.6]}
    light: {position: [-1.5, 2.0, 1.2, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.85, 0.85, 0.85], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.2, 0.2, 0.35], Kd: [0.35, 0.5, 0.8], Ks: [0.7, 0.6, 0.4], shininess: 16}

  - name: bricks_close_up
    tests: "A flat-faced cube with a coarse brick normal map, close up under a point light: shows whether the map's x and y go along T and B (the bricks are twice as long as tall) and whether the perturbed normal is normalised (the filter's blends across the mortar joints are short)."
    points: 2
    mesh: {kind: box, size: 1.6}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}]}
    camera: {eye: [0.3, 0.0, 3.1], fov_y: 45}
    light: {position: [1.2, 1.4, 1.8, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.75, 0.7], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.35, 0.2, 0.15], Kd: [0.75, 0.45, 0.3], Ks: [0.5, 0.5, 0.5], shininess: 20}
    textures:
      normal_map: {file: textures/bump_mapping/bricks_normal.png, filter: linear, wrap: repeat}

  - name: wide_view_point_light
    tests: "A point light below and to the side, seen with a wide field of view close up: shows whether v points from the fragment to the eye and l from the fragment to the light."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [-0.95, -0.35, 1.65], fov_y: 75}
    light: {position: [-2.2, -1.8, 0.9, 1.0], Ia: [0.15, 0.15, 0.15], Id: [0.75, 0.8, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.5, 0.3, 0.3], Kd: [0.6, 0.6, 0.3], Ks: [0.5, 0.5, 0.9], shininess: 40}

  - name: scaled_torus
    tests: "A torus scaled non-uniformly under a point light: the bitangent's sign and the normal's and tangent's matrices at once."
    points: 1
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.45}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 65}, {axis: [0, 1, 0], degrees: -30}]
      scale: [1.3, 1.0, 0.7]
    camera: {eye: [-1.8, 1.5, 3.0]}
    light: {position: [1.5, -0.5, 2.5, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.75], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.2, 0.3, 0.2], Kd: [0.6, 0.45, 0.35], Ks: [0.6, 0.6, 0.6], shininess: 28}
    textures:
      normal_map: {file: textures/bump_mapping/domes_torus.png, filter: linear, wrap: repeat}

  - name: light_from_behind_domes
    tests: "A directional light from behind the sphere of domes, the camera in front: most of what is seen faces away from the light, so a diffuse or specular term that is not clamped at zero there (an abs(), or a normal flipped towards the light) lights it."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.5, 0.4, 3.5]}
    light: {position: [-0.9, 0.6, -1.2, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.3, 0.3, 0.45], Kd: [0.7, 0.5, 0.3], Ks: [0.9, 0.9, 0.9], shininess: 4}

  - name: hidden_scaled_cube
    tests: "Hidden until the deadline: a scaled cube with shared corner normals and ripples, under another light, to check nothing was tuned to the visible scenes."
    points: 1
    hidden: true
    mesh: {kind: cube, size: 1.4}
    model:
      rotate: [{axis: [0, 1, 0], degrees: -40}, {axis: [1, 0, 0], degrees: 30}]
      scale: [1.25, 0.8, 1.0]
    camera: {eye: [-0.8, 1.0, 3.2]}
    light: {position: [-1.0, 1.8, 2.0, 1.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.8, 0.75], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.3, 0.2, 0.2], Kd: [0.7, 0.5, 0.4], Ks: [0.6, 0.6, 0.6], shininess: 24}
    textures:
      normal_map: {file: textures/bump_mapping/ripples_normal.png, filter: linear, wrap: repeat}
