# Phong shading: the lecture's exercise 'change n·h to r·v'.
# Every scene is designed to make one family of mistakes visible (docs/accuracy.md has the
# mistake corpus and the margins each threshold was chosen from).
assignment: phong
title: Phong shading
lighting_model: phong
order: 2
summary: >
  Shade each fragment with the Phong model: as Blinn-Phong, but the specular lobe is centred on the mirror
  direction r = reflect(-l, n): Ks·Is·max(r·v, 0)^shininess. Same uniforms, same scenes' kinds.

# The GLSL names the grader binds (docs/assignments.md): the lecture's own interface.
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

# accepted variants of the model solution (reference/solutions/phong/variants/NAME/): a scene passes
# when the render matches the model's reference or a variant's (docs/assignments.md, "Accepted variants")
variants:
  gated_specular: "the specular term zeroed where the light is behind the surface (l·n ≤ 0). The model leaves it ungated: with max(r·v, 0) alone a highlight can remain where l·n < 0."

defaults:
  resolution: [256, 256]
  points: 1
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  # The pass rule (docs/accuracy.md): a pixel passes if each channel lies within the
  # reference's range over its 3x3 neighbourhood +- tolerance/255, both ways; a scene
  # passes if at most max_failing_fraction of the object's pixels fail and SSIM >= min_ssim.
  # Calibrated (grader calibrate; docs/accuracy.md, "Calibration"): the corpus's correct variants fail 0.00 %
  # of pixels (SSIM 1.0000); the weakest of its 23 mistakes fails 10.34 % at its strongest scene, so 1 % sits
  # 10x below it. Simulated driver differences (python -m grader.robustness: +-0.5 px jitter, MSAA, fp16) keep
  # correct shaders at <= 0.07 % failing and SSIM >= 0.951, above the 0.90 floor; the gate catches every mistake.
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}
  partial_credit: {max_failing_fraction: 0.04, fraction: 0.5}

scenes:
  - name: rotated_camera
    tests: "A camera far off the z axis with a directional light: shows whether the light was moved to eye space with the view matrix."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.6, 1.9, 1.8]}
    light: {position: [1.0, 2.0, -0.6, 0.0], Ia: [0.3, 0.3, 0.3], Id: [0.9, 0.9, 0.85], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.15, 0.25, 0.6], Kd: [0.75, 0.35, 0.2], Ks: [0.5, 0.8, 0.5], shininess: 32}

  - name: coarse_sphere_point_light
    tests: "A very coarse sphere lit by a point light close by: shows whether the interpolated normal is re-normalised and l is computed per fragment."
    points: 2
    mesh: {kind: uv_sphere, stacks: 6, slices: 8}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.9, 3.3]}
    light: {position: [0.9, 0.8, 1.6, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.3, 0.3, 0.3], Kd: [0.2, 0.5, 0.8], Ks: [0.9, 0.7, 0.3], shininess: 12}

  - name: scaled_torus
    tests: "A torus squashed non-uniformly: shows whether normals are transformed by the inverse transpose of the model-view matrix."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [-1.0, 1.5, 2.0, 0.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.85], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.3, 0.15, 0.1], Kd: [0.3, 0.7, 0.35], Ks: [0.7, 0.7, 0.9], shininess: 90}

  - name: trefoil_point_light
    tests: "A non-convex model loaded from an OBJ file under a point light: shows the model as a whole, with normals in every direction."
    points: 1
    mesh: {kind: obj, file: models/trefoil.obj}
    model: {rotate: [{axis: [0, 1, 0], degrees: -30}], scale: [1.05, 1.05, 1.05]}
    camera: {eye: [-0.8, 1.4, 3.6]}
    light: {position: [1.5, 2.5, 2.0, 1.0], Ia: [0.2, 0.2, 0.25], Id: [0.8, 0.75, 0.7], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.4, 0.2, 0.4], Kd: [0.8, 0.6, 0.2], Ks: [0.6, 0.6, 0.6], shininess: 24}

  - name: smooth_cube
    tests: "A cube whose corner normals are shared: the interpolated normal is far from unit length, so skipping normalize() shows on every face."
    points: 1
    mesh: {kind: cube, size: 1.5}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}, {axis: [1, 0, 0], degrees: 25}]}
    light: {position: [0.6, 0.9, 1.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.7, 0.7, 0.7], Is: [0.6, 0.6, 0.6]}
    material: {Ka: [0.35, 0.35, 0.2], Kd: [0.7, 0.25, 0.5], Ks: [0.5, 0.9, 0.9], shininess: 8}

  - name: moved_point_light_wide_view
    tests: "A point light moved below and to the side, seen with a wide field of view close up: shows whether v points from the fragment to the eye."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [-0.95, -0.35, 1.65], fov_y: 75}
    light: {position: [-2.2, -1.8, 0.9, 1.0], Ia: [0.15, 0.15, 0.15], Id: [0.75, 0.8, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.5, 0.3, 0.3], Kd: [0.6, 0.6, 0.3], Ks: [0.5, 0.5, 0.9], shininess: 48}

  - name: point_light_behind_close
    tests: "A bright point light just behind the sphere's edge, closer than its radius, lights a thin rim brighter than 1: shows whether the unlit side gets only the ambient term (no abs() or flipped normal lighting it)."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [1.5, 0.5, 3.2]}
    light: {position: [1.4, 0.0, -0.5, 1.0], Ia: [0.2, 0.2, 0.2], Id: [1.5, 1.5, 1.5], Is: [1.5, 1.5, 1.5]}
    material: {Ka: [0.3, 0.3, 0.45], Kd: [0.95, 0.6, 0.3], Ks: [0.9, 0.9, 0.9], shininess: 4}

  - name: hidden_second_light_position
    tests: "Hidden until the deadline: the light moved to another place, to check nothing was tuned to the visible scenes."
    points: 1
    hidden: true
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {scale: [1.0, 0.8, 1.0]}
    camera: {eye: [-2.0, 1.0, 2.8]}
    light: {position: [-0.5, -1.5, 2.5, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.7, 0.6], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.2, 0.4, 0.3], Kd: [0.5, 0.3, 0.7], Ks: [0.8, 0.8, 0.5], shininess: 20}
