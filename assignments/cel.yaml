# Cel (toon) shading: the lecture's "discretisation of diffuse shading".
assignment: cel
title: Cel shading
lighting_model: cel
order: 3
summary: >
  Quantise the diffuse term into bands, floor(max(l·n, 0)·cel_levels) / cel_levels: with L = cel_levels it
  takes the L + 1 values 0, 1/L, …, (L − 1)/L, and 1 only where l·n = 1 exactly, so the lit side shows L
  bands. Turn the specular lobe into a spot with a hard edge, step(0.5, max(n·h, 0)^shininess): each pixel
  gets all of Ks·Is or none of it, no smoothstep() or blend at the rim (a soft edge fails the scenes that
  show the highlight). Ambient is Ka·Ia as in Blinn-Phong.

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
    cel_levels: {type: int, value: uniforms.cel_levels}

# accepted variants of the model solution (reference/solutions/cel/variants/NAME/): a scene passes
# when the render matches the model's reference or a variant's (docs/assignments.md, "Accepted variants")
variants:
  gated_specular: "the highlight spot zeroed where the light is behind the surface (l·n ≤ 0). The model leaves it ungated: with max(n·h, 0)^shininess alone a spot can remain on the unlit side."

defaults:
  resolution: [256, 256]
  points: 1
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  # Calibrated (grader calibrate; docs/accuracy.md, "Calibration"): the corpus's correct variants fail 0.00 %
  # of pixels (SSIM 1.0000); the weakest of its 23 mistakes fails 6.65 % at its strongest scene, so 1 % sits
  # 6.6x below it. min_ssim is 0.85, not 0.90: a diagonal half-pixel jitter moves the band edges and drops the
  # solution's SSIM to 0.876 (trefoil_five_bands, python -m grader.robustness) while its failing fraction stays
  # <= 0.06 %; 0.85 keeps a 0.02 SSIM margin. The gate catches every mistake without the SSIM floor.
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.85}
  partial_credit: {max_failing_fraction: 0.04, fraction: 0.5}

scenes:
  - name: four_bands_rotated_camera
    tests: "Four diffuse bands on a fine sphere seen from off the z axis: shows the band formula and whether the light is in eye space."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.4, 1.6, 2.2]}
    light: {position: [1.2, 1.8, -0.4, 0.0], Ia: [0.3, 0.3, 0.3], Id: [0.9, 0.9, 0.85], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.1, 0.2, 0.45], Kd: [0.8, 0.4, 0.2], Ks: [0.4, 0.6, 0.4], shininess: 24}
    uniforms: {cel_levels: 4}

  - name: three_bands_point_light
    tests: "Three bands and a highlight under a close point light: shows floor() against round() or ceil(), and the hard highlight edge (step(), not a smooth rim)."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.9, 3.3]}
    light: {position: [1.0, 1.1, 1.5, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.3, 0.3, 0.3], Kd: [0.2, 0.55, 0.8], Ks: [0.9, 0.7, 0.3], shininess: 10}
    uniforms: {cel_levels: 3}

  - name: seven_bands_scaled_torus
    tests: "Seven bands on a non-uniformly scaled torus: shows the normal matrix and the exact band count."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [-1.0, 1.5, 2.0, 0.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.85], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.3, 0.15, 0.1], Kd: [0.3, 0.7, 0.35], Ks: [0.7, 0.7, 0.9], shininess: 40}
    uniforms: {cel_levels: 7}

  - name: coarse_sphere_two_bands
    tests: "Two bands on a very coarse sphere: band edges only follow the reference if the normal is re-normalised per fragment."
    points: 1
    mesh: {kind: uv_sphere, stacks: 6, slices: 8}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.9, 3.3]}
    light: {position: [0.9, 0.8, 1.6, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.35, 0.3, 0.3], Kd: [0.7, 0.5, 0.25], Ks: [0.5, 0.6, 0.9], shininess: 16}
    uniforms: {cel_levels: 2}

  - name: trefoil_five_bands
    tests: "Five bands on a non-convex OBJ model under a point light: the model as a whole."
    points: 1
    mesh: {kind: obj, file: models/trefoil.obj}
    model: {rotate: [{axis: [0, 1, 0], degrees: -30}], scale: [1.05, 1.05, 1.05]}
    camera: {eye: [-0.8, 1.4, 3.6]}
    light: {position: [1.5, 2.5, 2.0, 1.0], Ia: [0.2, 0.2, 0.25], Id: [0.8, 0.75, 0.7], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.4, 0.2, 0.4], Kd: [0.8, 0.6, 0.2], Ks: [0.6, 0.6, 0.6], shininess: 30}
    uniforms: {cel_levels: 5}

  - name: smooth_cube_wide_view
    tests: "A cube with shared corner normals seen close up with a wide field of view: shows normalisation and the view vector in the hard highlight."
    points: 2
    mesh: {kind: cube, size: 1.5}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}, {axis: [1, 0, 0], degrees: 25}]}
    camera: {eye: [0.35, 0.45, 2.6], fov_y: 70}
    light: {position: [0.6, 0.9, 1.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.7, 0.7, 0.7], Is: [0.6, 0.6, 0.6]}
    material: {Ka: [0.35, 0.35, 0.2], Kd: [0.7, 0.25, 0.5], Ks: [0.5, 0.9, 0.9], shininess: 6}
    uniforms: {cel_levels: 4}

  - name: light_from_behind
    tests: "A directional light from behind the sphere with a wide highlight (shininess 1), the camera in front: shows whether the unlit side gets only the ambient term (no abs() or flipped normal lighting it)."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [1.1, 1.0, 3.4]}
    light: {position: [-0.75, 0.53, -1.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.9, 0.9, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.3, 0.3, 0.45], Kd: [0.9, 0.6, 0.3], Ks: [0.8, 0.8, 0.8], shininess: 1}
    uniforms: {cel_levels: 3}

  - name: point_light_close_to_the_surface
    tests: "A point light just above the sphere's surface, closer than the sphere's radius: the bands crowd where l turns quickly across the object."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [0.6, 0.8, 3.4]}
    light: {position: [0.45, 0.55, 1.05, 1.0], Ia: [0.15, 0.15, 0.15], Id: [0.8, 0.8, 0.8], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.3, 0.2, 0.2], Kd: [0.4, 0.6, 0.8], Ks: [0.7, 0.7, 0.7], shininess: 10}
    uniforms: {cel_levels: 4}

  - name: hidden_moved_light
    tests: "Hidden until the deadline: the light moved to another place, to check nothing was tuned to the visible scenes."
    points: 1
    hidden: true
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {scale: [1.0, 0.8, 1.0]}
    camera: {eye: [-2.0, 1.0, 2.8]}
    light: {position: [-0.5, -1.5, 2.5, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.7, 0.6], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.2, 0.4, 0.3], Kd: [0.5, 0.3, 0.7], Ks: [0.8, 0.8, 0.5], shininess: 20}
    uniforms: {cel_levels: 3}
