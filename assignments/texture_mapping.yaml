# Texture mapping: Blinn-Phong whose diffuse colour comes from a diffuse map and whose highlight is
# scaled by a specular map (the lecture's texmaterial_t, "diffuse_texture"). Every scene is designed to
# make one family of mistakes visible (docs/accuracy.md: the corpus and the margins). The PNG textures
# are made by scripts/make_texture_mapping_textures.py.
assignment: texture_mapping
title: Texture mapping
lighting_model: texture_mapping
order: 6
summary: >
  Blinn-Phong with its colours read from textures. The diffuse map D colours the surface: it multiplies
  both the ambient term and the diffuse term, Ka·Ia·D + max(Kd·D·(l·n)·Id, 0). The specular map S scales
  the highlight, Ks·S·Is·max(n·h, 0)^shininess; it never colours the diffuse term. Sample both maps in the
  fragment shader at the texture coordinates the vertex shader passes on (uv as the mesh gives it: no
  flip, no scale). The diffuse maps painted as colour images (bricks_albedo.png, uv_grid.png)
  are sRGB textures: GL decodes their texels to linear values when you sample them, so use texture() as it
  is, with no pow() of your own; the specular maps and the procedural textures are linear data. Each scene
  below lists its textures and says which are sRGB.

# The GLSL names the grader binds (docs/assignments.md): the lecture's interface plus the texture
# coordinates and the two maps.
interface:
  glsl: ["330 core"]
  attributes: {position: position, normal: normal, texcoord: texcoord}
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
    diffuse_map:
      type: sampler2D
      value: textures.diffuse
      doc: "the diffuse map D (colours ambient and diffuse); where it is sRGB, texture() returns it already decoded to linear"
    specular_map:
      type: sampler2D
      value: textures.specular
      doc: "the specular map S (linear: scales the highlight per texel)"

# The lighting model reads the textures named diffuse and specular (grader/lighting.py).
textures:
  # no mipmaps on the sRGB albedo: how glGenerateMipmap filters an sRGB texture is left to the driver
  # (llvmpipe differs from a box filter by one sRGB code in 8-12 % of texels: docs/accuracy.md)
  diffuse: {file: textures/texture_mapping/bricks_albedo.png, srgb: true, wrap: repeat, filter: linear}
  specular: {file: textures/texture_mapping/bricks_specular.png, mipmaps: true, wrap: repeat, filter: linear}

defaults:
  resolution: [256, 256]
  points: 1
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  # Calibrated (grader calibrate; docs/accuracy.md, "Textured assignments"): correct variants fail 0.00 % of
  # pixels (SSIM 1.0000), the weakest of the 22 mistakes fails 29.2 % at its strongest scene: the shipped
  # defaults hold. Under simulated driver differences (python -m grader.robustness) correct shaders fail at most
  # 0.45 % of pixels; side_lit_cube_ambient's floor is lower (below).
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}
  partial_credit: {max_failing_fraction: 0.04, fraction: 0.5}

# accepted variants of the model solution (reference/solutions/texture_mapping/variants/NAME/): a scene passes
# when the render matches the model's reference or a variant's (docs/assignments.md, "Accepted variants")
variants:
  gated_specular: "the specular term zeroed where the light is behind the surface (l·n ≤ 0). The model leaves it ungated: with max(n·h, 0) alone a thin highlight can remain where l·n < 0."

scenes:
  - name: bricks_sphere_rotated_camera
    tests: "Bricks on a fine sphere seen from off the z axis under a directional light: moss grows from the bottom rows (v flipped or u and v swapped shows), the mid-tone sRGB colours show a missing or doubled decode, and the light must be in eye space."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {rotate: [{axis: [0, 1, 0], degrees: -30}]}
    camera: {eye: [2.4, -1.3, 2.0]}
    light: {position: [1.2, -0.5, 1.0, 0.0], Ia: [0.3, 0.3, 0.3], Id: [0.9, 0.9, 0.85], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.5, 0.5, 0.5], Kd: [0.95, 0.95, 0.95], Ks: [0.7, 0.7, 0.7], shininess: 24}

  - name: uv_grid_box_point_light
    tests: "A flat-faced box with a grid texture under a close point light: every face shows the texture's orientation (a flip, a swap, a scale or an offset of uv moves the bars and dots) and l must be computed per fragment."
    points: 2
    mesh: {kind: box, size: 1.5}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}, {axis: [1, 0, 0], degrees: 25}]}
    camera: {eye: [0.5, 0.6, 3.4]}
    light: {position: [1.2, 1.6, 2.0, 1.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.85], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.6, 0.6, 0.6], Kd: [0.9, 0.9, 0.9], Ks: [0.6, 0.6, 0.6], shininess: 16}
    textures:
      diffuse: {file: textures/texture_mapping/uv_grid.png, srgb: true, wrap: clamp, filter: linear}
      specular: {procedural: checker, size: [64, 64], cells: 4, colors: [[0.9, 0.9, 0.9], [0.1, 0.1, 0.1]], mipmaps: true, wrap: clamp}

  - name: checker_coarse_sphere
    tests: "A fine checker on a very coarse sphere under a point light: the checker stays sharp only if the texture is sampled per fragment, and the shading is right only with a re-normalised normal."
    points: 2
    mesh: {kind: uv_sphere, stacks: 8, slices: 12}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.8, 3.3]}
    light: {position: [0.9, 0.8, 1.6, 1.0], Ia: [0.25, 0.25, 0.25], Id: [0.8, 0.8, 0.8], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.5, 0.5, 0.5], Kd: [0.85, 0.85, 0.85], Ks: [0.5, 0.5, 0.5], shininess: 12}
    textures:
      diffuse: {procedural: checker, size: [128, 128], cells: 16, colors: [[0.85, 0.75, 0.3], [0.15, 0.3, 0.6]], mipmaps: true}
      specular: {procedural: gradient, size: [64, 64], direction: v, colors: [[0.1, 0.1, 0.1], [1.0, 1.0, 1.0]], mipmaps: true}

  - name: scaled_torus_bricks
    tests: "Bricks on a non-uniformly scaled torus: shows whether normals use the inverse transpose of the model-view matrix; the bricks wrap around ring and tube."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [-1.0, 1.5, 2.0, 0.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.85], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.5, 0.5, 0.5], Kd: [0.9, 0.9, 0.9], Ks: [0.7, 0.7, 0.7], shininess: 30}

  - name: wide_highlight_specular_map
    tests: "A broad highlight across the grid texture's sphere, its strength set by a striped specular map: shows whether the specular map scales the highlight (and only the highlight)."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {rotate: [{axis: [1, 0, 0], degrees: -15}]}
    camera: {eye: [0.3, 0.5, 3.4]}
    light: {position: [0.4, 0.6, 1.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.6, 0.6, 0.6], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.6, 0.6, 0.6], Kd: [0.8, 0.8, 0.8], Ks: [0.9, 0.9, 0.9], shininess: 6}
    textures:
      diffuse: {file: textures/texture_mapping/uv_grid.png, srgb: true, wrap: repeat, filter: linear}
      specular: {procedural: checker, size: [64, 64], cells: 8, colors: [[1.0, 1.0, 1.0], [0.0, 0.0, 0.0]], mipmaps: true}

  - name: side_lit_cube_ambient
    tests: "A cube with smooth corner normals lit from the side, half of it in shadow: the shadowed half shows the ambient term alone, which the diffuse map must colour too."
    points: 1
    mesh: {kind: cube, size: 1.5}
    model: {rotate: [{axis: [0, 1, 0], degrees: 40}, {axis: [1, 0, 0], degrees: 20}]}
    camera: {eye: [0.35, 0.45, 2.9]}
    light: {position: [-1.0, 0.3, -0.2, 0.0], Ia: [0.55, 0.55, 0.55], Id: [0.8, 0.8, 0.8], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.8, 0.8, 0.8], Kd: [0.8, 0.8, 0.8], Ks: [0.6, 0.6, 0.6], shininess: 20}
    # the brick pattern fills the frame: a diagonal half-pixel jitter drops the solution's SSIM to 0.9005 here
    # (failing 0.45 % of pixels); 0.88 keeps the 0.02 margin, and the gate catches every mistake without it
    thresholds: {min_ssim: 0.88}

  - name: light_inside_torus_checker
    tests: "A light checker on a torus with a bright point light in its hole, closer to the surface than the torus's radius: the inner side is lit and its sum clipped by the screen, while the outer side, facing away from the light, gets the ambient term alone (no abs() or flipped normal lighting it)."
    points: 1
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model: {rotate: [{axis: [1, 0, 0], degrees: 35}]}
    camera: {eye: [0.4, 1.0, 4.6]}
    light: {position: [0.0, -0.4, -0.3, 1.0], Ia: [0.3, 0.3, 0.3], Id: [1.3, 1.25, 1.2], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.6, 0.6, 0.6], Kd: [0.95, 0.95, 0.95], Ks: [0.9, 0.9, 0.9], shininess: 2}
    textures:
      diffuse: {procedural: checker, size: [64, 64], cells: 8, colors: [[0.95, 0.85, 0.6], [0.35, 0.55, 0.8]], mipmaps: true}
      specular: {procedural: gradient, size: [64, 64], direction: u, colors: [[0.3, 0.3, 0.3], [1.0, 1.0, 1.0]], mipmaps: true}

  - name: hidden_moved_light
    tests: "Hidden until the deadline: the light moved below the model, to check nothing was tuned to the visible scenes."
    points: 1
    hidden: true
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {scale: [1.0, 0.8, 1.0], rotate: [{axis: [0, 1, 0], degrees: 70}]}
    camera: {eye: [-2.0, -0.6, 2.8]}
    light: {position: [-0.5, -1.5, 2.5, 1.0], Ia: [0.3, 0.3, 0.3], Id: [0.8, 0.75, 0.7], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.6, 0.6, 0.6], Kd: [0.9, 0.9, 0.9], Ks: [0.6, 0.6, 0.6], shininess: 20}
