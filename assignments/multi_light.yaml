# Several lights: the lecture's "upload multiple lights and use a loop in the fragment shader".
assignment: multi_light
title: Several lights
lighting_model: multi_light
order: 4
summary: >
  Sum the Blinn-Phong model over the first num_lights entries of the light arrays (#define MAX_LIGHTS 8). Lights
  may be of either kind (w = 0 directional, w = 1 point) and each contributes its own ambient term Ka·Ia[i].

# The GLSL names the grader binds (docs/assignments.md): the lecture's own interface.
interface:
  glsl: ["330 core"]
  attributes: {position: position, normal: normal}
  uniforms:
    model_matrix: {type: mat4, value: model_matrix}
    view_matrix: {type: mat4, value: view_matrix}
    projection_matrix: {type: mat4, value: projection_matrix}
    num_lights: {type: int, value: num_lights}
    light_position: {type: vec4, count: 8, value: "lights[i].position"}
    Ia: {type: vec4, count: 8, value: "lights[i].Ia"}
    Id: {type: vec4, count: 8, value: "lights[i].Id"}
    Is: {type: vec4, count: 8, value: "lights[i].Is"}
    Ka: {type: vec4, value: material.Ka}
    Kd: {type: vec4, value: material.Kd}
    Ks: {type: vec4, value: material.Ks}
    shininess: {type: float, value: material.shininess}
  # array slots past num_lights hold a bright decoy, not zeros: a loop to the array's end must show
  unused_light: {position: [0.3, -1.0, 0.6, 0.0], Ia: [0.25, 0.0, 0.25], Id: [0.6, 0.0, 0.6], Is: [0.6, 0.6, 0.0]}

# accepted variants of the model solution (reference/solutions/multi_light/variants/NAME/): a scene passes
# when the render matches the model's reference or a variant's (docs/assignments.md, "Accepted variants")
variants:
  gated_specular: "each light's specular term zeroed where that light is behind the surface (l·n ≤ 0). The model leaves it ungated: with max(n·h, 0) alone a thin highlight can remain where l·n < 0."
  clamped_per_light: "each light's contribution clamped to [0, 1] before the sum. The model clamps only the sum (the screen does); they differ only where one light alone is brighter than 1."

defaults:
  resolution: [256, 256]
  points: 1
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  # Calibrated (grader calibrate; docs/accuracy.md, "Calibration"): the corpus's correct variants fail 0.00 %
  # of pixels (SSIM 1.0000), but a gated specular, which matches the model's reference in five_lights_trefoil,
  # fails 0.77 % of it there (the gated_specular variant's reference is tried only where the model's does not
  # match); the weakest of its 21 mistakes fails 35.62 % at its strongest scene. Simulated
  # driver differences (python -m grader.robustness) push correct shaders to 0.42 % failing (jitter + MSAA +
  # fp16 at once) and SSIM 0.945: 1 % keeps a 2.4x margin there; the gate catches every mistake.
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}
  partial_credit: {max_failing_fraction: 0.04, fraction: 0.5}

scenes:
  - name: one_point_light
    tests: "A single point light: the loop must work for num_lights = 1 (no hard-coded count) and the light must be in eye space."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.2, 1.5, 2.5]}
    lights:
      - {position: [1.8, 1.4, 1.0, 1.0], Ia: [0.25, 0.2, 0.2], Id: [0.85, 0.8, 0.75], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.3, 0.3, 0.5], Kd: [0.7, 0.4, 0.3], Ks: [0.6, 0.8, 0.6], shininess: 32}

  - name: two_lights_mixed
    tests: "A directional and a point light of different colours: shows both light kinds in one loop and the sum of both."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [-1.6, 1.2, 3.0]}
    lights:
      - {position: [-1.0, 0.6, 0.8, 0.0], Ia: [0.1, 0.05, 0.05], Id: [0.7, 0.3, 0.2], Is: [0.8, 0.5, 0.4]}
      - {position: [1.2, 1.4, 1.8, 1.0], Ia: [0.05, 0.05, 0.12], Id: [0.2, 0.3, 0.7], Is: [0.4, 0.5, 0.9]}
    material: {Ka: [0.6, 0.6, 0.6], Kd: [0.8, 0.8, 0.8], Ks: [0.7, 0.7, 0.7], shininess: 40}

  - name: three_lights_per_light_ambient
    tests: "Three lights with distinct ambient colours: shows that every light adds its own Ka·Ia[i], not only the first."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 60}, {axis: [0, 0, 1], degrees: -20}]
      scale: [1.3, 0.5, 0.95]
    camera: {eye: [0.5, 1.6, 4.2]}
    lights:
      - {position: [0.0, 1.0, 1.0, 0.0], Ia: [0.2, 0.0, 0.0], Id: [0.5, 0.2, 0.2], Is: [0.5, 0.3, 0.3]}
      - {position: [-2.0, 0.5, 1.0, 1.0], Ia: [0.0, 0.2, 0.0], Id: [0.2, 0.5, 0.2], Is: [0.3, 0.5, 0.3]}
      - {position: [1.5, -1.0, 2.0, 1.0], Ia: [0.0, 0.0, 0.25], Id: [0.2, 0.2, 0.5], Is: [0.3, 0.3, 0.6]}
    material: {Ka: [0.8, 0.8, 0.8], Kd: [0.7, 0.7, 0.7], Ks: [0.6, 0.6, 0.6], shininess: 64}

  - name: five_lights_trefoil
    tests: "Five lights of both kinds around a non-convex OBJ model: the loop bound, array indexing and accumulation."
    points: 2
    mesh: {kind: obj, file: models/trefoil.obj}
    model: {rotate: [{axis: [0, 1, 0], degrees: -30}], scale: [1.05, 1.05, 1.05]}
    camera: {eye: [-0.8, 1.4, 3.6]}
    lights:
      - {position: [1.5, 2.5, 2.0, 1.0], Ia: [0.05, 0.05, 0.05], Id: [0.4, 0.35, 0.3], Is: [0.4, 0.4, 0.4]}
      - {position: [-1.0, 0.2, 0.5, 0.0], Ia: [0.03, 0.0, 0.03], Id: [0.3, 0.1, 0.3], Is: [0.3, 0.2, 0.3]}
      - {position: [0.0, -2.0, 1.5, 1.0], Ia: [0.0, 0.04, 0.0], Id: [0.1, 0.35, 0.1], Is: [0.2, 0.4, 0.2]}
      - {position: [2.0, 0.0, -1.0, 0.0], Ia: [0.0, 0.0, 0.05], Id: [0.1, 0.1, 0.4], Is: [0.2, 0.2, 0.5]}
      - {position: [-0.5, 1.5, 2.5, 1.0], Ia: [0.04, 0.03, 0.0], Id: [0.3, 0.25, 0.05], Is: [0.3, 0.3, 0.1]}
    material: {Ka: [0.8, 0.7, 0.9], Kd: [0.9, 0.8, 0.7], Ks: [0.7, 0.7, 0.7], shininess: 20}

  - name: coarse_sphere_close_lights
    tests: "Two point lights close to a very coarse sphere: shows normal re-normalisation for every light."
    points: 2
    mesh: {kind: uv_sphere, stacks: 6, slices: 8}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.9, 3.3]}
    lights:
      - {position: [0.9, 0.8, 1.6, 1.0], Ia: [0.1, 0.1, 0.1], Id: [0.6, 0.5, 0.4], Is: [0.7, 0.6, 0.5]}
      - {position: [-1.2, -0.3, 1.4, 1.0], Ia: [0.05, 0.05, 0.1], Id: [0.3, 0.4, 0.6], Is: [0.4, 0.5, 0.7]}
    material: {Ka: [0.5, 0.5, 0.5], Kd: [0.8, 0.8, 0.8], Ks: [0.8, 0.8, 0.8], shininess: 12}

  - name: eight_lights_cube
    tests: "All eight lights on a cube with shared corner normals: shows the full array is used, its first light and its last."
    points: 1
    mesh: {kind: cube, size: 1.5}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}, {axis: [1, 0, 0], degrees: 25}]}
    lights:
      - {position: [1.0, 1.0, 1.0, 0.0], Ia: [0.02, 0.02, 0.02], Id: [0.15, 0.1, 0.1], Is: [0.2, 0.2, 0.2]}
      - {position: [-1.0, 1.0, 1.0, 0.0], Ia: [0.02, 0.02, 0.02], Id: [0.1, 0.15, 0.1], Is: [0.2, 0.2, 0.2]}
      - {position: [1.0, -1.0, 1.0, 0.0], Ia: [0.02, 0.02, 0.02], Id: [0.1, 0.1, 0.15], Is: [0.2, 0.2, 0.2]}
      - {position: [-1.0, -1.0, 1.0, 0.0], Ia: [0.02, 0.02, 0.02], Id: [0.15, 0.15, 0.1], Is: [0.2, 0.2, 0.2]}
      - {position: [2.0, 0.0, 2.0, 1.0], Ia: [0.02, 0.02, 0.02], Id: [0.1, 0.15, 0.15], Is: [0.2, 0.2, 0.2]}
      - {position: [-2.0, 0.0, 2.0, 1.0], Ia: [0.02, 0.02, 0.02], Id: [0.15, 0.1, 0.15], Is: [0.2, 0.2, 0.2]}
      - {position: [0.0, 2.0, 2.0, 1.0], Ia: [0.02, 0.02, 0.02], Id: [0.12, 0.12, 0.12], Is: [0.2, 0.2, 0.2]}
      - {position: [0.0, -2.0, 2.0, 1.0], Ia: [0.03, 0.0, 0.03], Id: [0.12, 0.05, 0.12], Is: [0.2, 0.1, 0.2]}
    material: {Ka: [0.9, 0.9, 0.9], Kd: [0.9, 0.8, 0.8], Ks: [0.6, 0.6, 0.6], shininess: 16}

  - name: light_from_behind
    tests: "A directional light from behind the sphere and a dim point light in front, with a wide highlight (shininess 1), the camera in front: shows whether the side away from each light gets only its ambient term (no abs() or flipped normal lighting it)."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [0.5, 0.4, 3.5]}
    lights:
      - {position: [-0.9, 0.6, -1.2, 0.0], Ia: [0.1, 0.1, 0.1], Id: [0.7, 0.7, 0.7], Is: [1.0, 1.0, 1.0]}
      - {position: [1.6, -1.2, 2.6, 1.0], Ia: [0.05, 0.05, 0.05], Id: [0.25, 0.3, 0.4], Is: [0.2, 0.2, 0.2]}
    material: {Ka: [0.3, 0.3, 0.45], Kd: [0.7, 0.5, 0.3], Ks: [0.9, 0.9, 0.9], shininess: 1}

  - name: hidden_four_lights
    tests: "Hidden until the deadline: four lights in other places, to check nothing was tuned to the visible scenes."
    points: 1
    hidden: true
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {scale: [1.0, 0.8, 1.0]}
    camera: {eye: [-2.0, 1.0, 2.8]}
    lights:
      - {position: [-0.5, -1.5, 2.5, 1.0], Ia: [0.05, 0.05, 0.05], Id: [0.4, 0.3, 0.2], Is: [0.5, 0.5, 0.5]}
      - {position: [1.0, 1.0, 0.0, 0.0], Ia: [0.05, 0.0, 0.0], Id: [0.3, 0.2, 0.2], Is: [0.3, 0.3, 0.3]}
      - {position: [-2.0, 2.0, 1.0, 1.0], Ia: [0.0, 0.05, 0.0], Id: [0.2, 0.3, 0.2], Is: [0.3, 0.3, 0.3]}
      - {position: [0.0, 0.0, 3.0, 1.0], Ia: [0.0, 0.0, 0.05], Id: [0.2, 0.2, 0.3], Is: [0.3, 0.3, 0.3]}
    material: {Ka: [0.6, 0.8, 0.7], Kd: [0.8, 0.6, 0.9], Ks: [0.8, 0.8, 0.5], shininess: 20}
