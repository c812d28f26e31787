# Toon shading through a ramp texture: the cel assignment's bands read from a 1-D colour ramp
# (uniform sampler2D diffuse_ramp) instead of computed with floor(). Every scene is designed to make
# one family of mistakes visible (docs/accuracy.md: the corpus and the margins). The PNG ramps are made
# by scripts/make_texture_mapping_textures.py.
assignment: toon_ramp
title: Toon shading with a ramp texture
lighting_model: toon_ramp
order: 9
summary: >
  Toon (cel) shading whose diffuse bands come from a ramp texture: look the band colour up at
  u = max(l·n, 0), v = 0.5, R = texture(diffuse_ramp, vec2(max(dot(l, n), 0.0), 0.5)).rgb, and shade
  I = Ka·Ia + Kd·Id·R + Ks·Is·step(0.5, max(n·h, 0)^shininess). The grader binds the ramp with nearest
  filtering and clamp to edge, so every band is one exact colour, its edges are where l·n crosses a texel
  boundary, and u = 1 reads the last texel: use texture() as it is (no filtering of your own). The band
  colours are the ramp image's middle row; its top and bottom rows hold other colours, so the lookup must
  stay on v = 0.5. The ramps are linear data (not sRGB), and their bands are not of equal width.

# The GLSL names the grader binds (docs/assignments.md): the lecture's interface plus the ramp.
interface:
  glsl: ["330 core"]
  attributes: {position: position, normal: normal}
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
    diffuse_ramp:
      type: sampler2D
      value: textures.ramp
      doc: "the toon ramp R: band colours along u in its middle row (v = 0.5); nearest filtering, clamp to edge"

# The lighting model reads the texture named ramp (grader/lighting.py).
textures:
  ramp: {file: textures/toon_ramp/ramp_warm.png, filter: nearest, wrap: clamp}

defaults:
  resolution: [256, 256]
  points: 1
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  # Calibrated (grader calibrate; docs/accuracy.md, "Textured assignments"): correct variants fail 0.00 % of
  # pixels (SSIM 1.0000), the weakest of the 22 mistakes fails 6.85 % at its strongest scene. min_ssim is 0.83:
  # hard band edges cost SSIM under a sub-pixel shift (python -m grader.robustness: the solution drops to 0.859
  # in trefoil_five_band_ramp under a diagonal half-pixel jitter, failing 0.02 % of pixels), and 0.83 keeps the
  # 0.02 margin; the gate catches every mistake without the SSIM floor.
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.83}
  partial_credit: {max_failing_fraction: 0.04, fraction: 0.5}

# accepted variants of the model solution (reference/solutions/toon_ramp/variants/NAME/): a scene passes
# when the render matches the model's reference or a variant's (docs/assignments.md, "Accepted variants")
variants:
  gated_specular: "the hard highlight zeroed where the light is behind the surface (l·n ≤ 0). The model leaves it ungated: with max(n·h, 0) alone a highlight can remain where l·n < 0."

scenes:
  - name: warm_ramp_rotated_camera
    tests: "The four-band warm ramp on a fine sphere seen from off the z axis: shows the ramp lookup at u = max(l·n, 0) on its middle row, and whether the light is in eye space."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.4, 1.6, 2.2]}
    light: {position: [1.2, 1.8, -0.4, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.9, 0.9, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.3, 0.3, 0.35], Kd: [0.85, 0.85, 0.85], Ks: [0.4, 0.4, 0.4], shininess: 24}

  - name: cool_ramp_point_light
    tests: "The three-band cool ramp under a close point light: the band edges follow l·n; a lookup off the middle row, or from n·v, moves them."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.9, 3.3]}
    light: {position: [1.4, 1.1, 1.0, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.9, 0.9, 0.9], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.25, 0.25, 0.25], Kd: [0.9, 0.9, 0.9], Ks: [0.5, 0.45, 0.3], shininess: 10}
    textures:
      ramp: {file: textures/toon_ramp/ramp_cool.png, filter: nearest, wrap: clamp}

  - name: scaled_torus_warm_ramp
    tests: "The warm ramp on a non-uniformly scaled torus: shows the normal matrix in the band shapes."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [-1.0, 1.5, 2.0, 0.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.85], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.3, 0.25, 0.2], Kd: [0.9, 0.9, 0.9], Ks: [0.7, 0.7, 0.9], shininess: 40}

  - name: coarse_sphere_cool_ramp
    tests: "The cool ramp on a very coarse sphere: band edges only follow the reference if the normal is re-normalised per fragment."
    points: 1
    mesh: {kind: uv_sphere, stacks: 6, slices: 8}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.9, 3.3]}
    light: {position: [0.9, 0.8, 1.6, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.85, 0.85, 0.85], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.3, 0.3, 0.3], Kd: [0.9, 0.85, 0.8], Ks: [0.5, 0.6, 0.9], shininess: 16}
    textures:
      ramp: {file: textures/toon_ramp/ramp_cool.png, filter: nearest, wrap: clamp}

  - name: back_lit_sphere_dark_side
    tests: "A sphere lit from behind and to the side, most of it facing away from the light: the unlit side must read the ramp's first texel (u = 0)."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [0.5, 0.4, 3.4]}
    light: {position: [-1.5, 0.8, -0.3, 0.0], Ia: [0.15, 0.15, 0.15], Id: [0.9, 0.9, 0.9], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.3, 0.3, 0.3], Kd: [0.9, 0.9, 0.9], Ks: [0.6, 0.6, 0.6], shininess: 12}

  - name: trefoil_five_band_ramp
    tests: "A generated ramp of five equal bands on a non-convex OBJ model under a point light: the model as a whole."
    points: 1
    mesh: {kind: obj, file: models/trefoil.obj}
    model: {rotate: [{axis: [0, 1, 0], degrees: -30}], scale: [1.05, 1.05, 1.05]}
    camera: {eye: [-0.8, 1.4, 3.6]}
    light: {position: [1.5, 2.5, 2.0, 1.0], Ia: [0.2, 0.2, 0.25], Id: [0.85, 0.8, 0.75], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.35, 0.25, 0.35], Kd: [0.9, 0.9, 0.9], Ks: [0.6, 0.6, 0.6], shininess: 30}
    textures:
      ramp:
        procedural: ramp
        size: [10, 1]
        colors: [[0.1, 0.05, 0.2], [0.35, 0.15, 0.3], [0.6, 0.3, 0.3], [0.85, 0.55, 0.35], [1.0, 0.85, 0.5]]
        filter: nearest
        wrap: clamp

  - name: smooth_cube_wide_highlight
    tests: "A cube with shared corner normals seen close up with a wide field of view and a low exponent: a large hard highlight shows its threshold and the view vector."
    points: 2
    mesh: {kind: cube, size: 1.5}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}, {axis: [1, 0, 0], degrees: 25}]}
    camera: {eye: [0.35, 0.45, 2.6], fov_y: 70}
    light: {position: [0.6, 0.9, 1.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.75, 0.75, 0.75], Is: [0.6, 0.6, 0.6]}
    material: {Ka: [0.35, 0.35, 0.2], Kd: [0.9, 0.8, 0.85], Ks: [0.5, 0.9, 0.9], shininess: 6}

  - name: light_inside_torus
    tests: "The warm ramp on a torus with a point light in its hole, closer to the surface than the torus's radius: the inner side shows the bands, the outer side, facing away from the light, reads the ramp's first texel (no abs() or flipped normal lighting it with bands or a highlight)."
    points: 1
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model: {rotate: [{axis: [1, 0, 0], degrees: 35}]}
    camera: {eye: [0.4, 1.0, 4.6]}
    light: {position: [0.0, -0.4, -0.3, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.9, 0.9, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.3, 0.3, 0.35], Kd: [0.85, 0.85, 0.85], Ks: [0.6, 0.6, 0.6], shininess: 1}

  - name: hidden_moved_light
    tests: "Hidden until the deadline: the light moved to another place, to check nothing was tuned to the visible scenes."
    points: 1
    hidden: true
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {scale: [1.0, 0.8, 1.0]}
    camera: {eye: [-2.0, 1.0, 2.8]}
    light: {position: [-0.5, -1.5, 2.5, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.85, 0.8, 0.75], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.25, 0.35, 0.3], Kd: [0.9, 0.9, 0.9], Ks: [0.8, 0.8, 0.5], shininess: 20}
    textures:
      ramp: {file: textures/toon_ramp/ramp_cool.png, filter: nearest, wrap: clamp}
