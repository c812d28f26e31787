# Moving light sources: the lecture's exercise "try to move light sources" (hint: the shaders do not
# have to be changed). Every scene is an animation (docs/assignments.md, "Animations"): the host moves a
# point light around the object and draws one frame per position with the same shader; each frame is
# graded against its own reference. Each scene is designed so that one family of mistakes shows in some
# of its frames (docs/accuracy.md, "moving_light").
assignment: moving_light
title: Moving light sources
lighting_model: moving_light
order: 10
summary: >
  Shade each fragment with the Blinn-Phong model under a point light that moves: ambient Ka·Ia, diffuse
  max(Kd·(l·n)·Id, 0) and specular Ks·Is·max(n·h, 0)^shininess, in eye space. Every scene is an animation
  of at least 8 frames in which the host program moves the light around the object and uploads each
  frame's light_position before drawing it. The shader stays the same from frame to frame: read
  light_position wherever it is, never a position of your own, and keep the result right when the light
  passes behind the object. A scene passes when its frames do (all of them, unless the scene says a share).

# The lecture's own interface, as for blinn_phong. No time uniform: the light moves because the host
# uploads another light_position, and a shader has nothing to do with the frame's time (a uniform the
# interface declares must be read by the reference solution; docs/assignments.md, "Reference safety").
interface:
  glsl: ["330 core"]
  attributes: {position: position, normal: normal}
  uniforms:
    model_matrix: {type: mat4, value: model_matrix}
    view_matrix: {type: mat4, value: view_matrix}
    projection_matrix: {type: mat4, value: projection_matrix}
    light_position: {type: vec4, value: light.position, doc: "this frame's point light position, world space, w = 1"}
    Ia: {type: vec4, value: light.Ia}
    Id: {type: vec4, value: light.Id}
    Is: {type: vec4, value: light.Is}
    Ka: {type: vec4, value: material.Ka}
    Kd: {type: vec4, value: material.Kd}
    Ks: {type: vec4, value: material.Ks}
    shininess: {type: float, value: material.shininess}

# accepted variants of the model solution (reference/solutions/moving_light/variants/NAME/): a scene
# passes when each frame matches the model's reference or, all frames alike, a variant's
# (docs/assignments.md, "Accepted variants")
variants:
  gated_specular: "the specular term zeroed where the light is behind the surface (l·n ≤ 0). The model leaves it ungated: with max(n·h, 0) alone a thin highlight can remain where l·n < 0 while the light passes behind the object."

defaults:
  # 192 x 192: eight frames per scene cost eight renders and comparisons (docs/performance.md)
  resolution: [192, 192]
  points: 1
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  # Started from the shipped defaults; calibrated with grader calibrate (docs/accuracy.md, "moving_light").
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}
  partial_credit: {max_failing_fraction: 0.04, fraction: 0.5}

# In a scene with light_orbit, the light's position is replaced frame by frame by the orbit's point (its w
# kept): the position written under light: only says what kind of light it is, its xyz is not used.
scenes:
  - name: orbit_rotated_camera
    tests: "The light circles the sphere and passes behind it, seen by a camera far off the z axis: shows whether each frame reads the light the host moved, and brings it to eye space with the view matrix."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.3, 1.6, 2.3]}
    light: {position: [0.0, 1.2, 2.4, 1.0], Ia: [0.25, 0.25, 0.25], Id: [0.9, 0.85, 0.8], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.2, 0.25, 0.55], Kd: [0.75, 0.4, 0.2], Ks: [0.6, 0.7, 0.6], shininess: 32}
    frames:
      count: 8
      light_orbit: {centre: [0, 0, 0], radius: 2.4, height: 1.2}

  - name: orbit_behind_coarse_sphere
    tests: "A very coarse sphere with the light orbiting close to it, behind it for half of the frames: shows whether the interpolated normal is re-normalised, l is computed per fragment, and the diffuse term is clamped when the light is behind the surface."
    points: 2
    mesh: {kind: uv_sphere, stacks: 6, slices: 8}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.8, 3.3]}
    light: {position: [0.0, 0.4, 1.6, 1.0], Ia: [0.35, 0.35, 0.35], Id: [0.8, 0.8, 0.8], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.45, 0.4, 0.35], Kd: [0.2, 0.5, 0.8], Ks: [0.9, 0.7, 0.3], shininess: 12}
    frames:
      count: 8
      light_orbit: {radius: 1.6, height: 0.4, start: 20}

  - name: orbit_scaled_torus
    tests: "A torus squashed non-uniformly while the light circles above it: shows whether normals are transformed by the inverse transpose of the model-view matrix, with the highlight sweeping over every side."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [0.0, 1.8, 2.6, 1.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.85], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.3, 0.15, 0.1], Kd: [0.3, 0.7, 0.35], Ks: [0.7, 0.7, 0.9], shininess: 90}
    frames:
      count: 8
      light_orbit: {radius: 2.6, height: 1.8, start: 10}

  - name: orbit_wide_view
    tests: "A camera close up with a wide field of view, the light circling below it: shows whether v points from the fragment to the eye, as the highlight moves towards the image's edges."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [-0.95, -0.35, 1.65], fov_y: 75}
    light: {position: [0.0, -1.4, 2.2, 1.0], Ia: [0.15, 0.15, 0.15], Id: [0.75, 0.8, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.5, 0.3, 0.3], Kd: [0.6, 0.6, 0.3], Ks: [0.5, 0.5, 0.9], shininess: 48}
    frames:
      count: 8
      light_orbit: {radius: 2.2, height: -1.4, start: -60}

  - name: orbit_translated_trefoil
    tests: "A knot moved away from the origin with the light circling it where it stands: shows the light as the host placed it in the world, not moved with the model."
    points: 1
    mesh: {kind: obj, file: models/trefoil.obj}
    model: {translate: [0.5, -0.3, -0.6], rotate: [{axis: [0, 1, 0], degrees: -30}]}
    camera: {eye: [-0.4, 1.2, 3.4], target: [0.5, -0.3, -0.6]}
    light: {position: [0.5, 1.0, 1.6, 1.0], Ia: [0.2, 0.2, 0.25], Id: [0.8, 0.75, 0.7], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.4, 0.2, 0.4], Kd: [0.8, 0.6, 0.2], Ks: [0.6, 0.6, 0.6], shininess: 24}
    frames:
      count: 8
      light_orbit: {centre: [0.5, -0.3, -0.6], radius: 2.2, height: 1.3, start: 15}

  - name: sixteen_frames_round_cube
    tests: "Sixteen frames of the light sweeping over a cube whose corner normals are shared, 14 of which must pass: the interpolated normal is far from unit length, so skipping normalize() shows as the highlight crosses the faces."
    points: 1
    mesh: {kind: cube, size: 1.5}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}, {axis: [1, 0, 0], degrees: 25}]}
    light: {position: [0.0, 1.5, 2.5, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.7, 0.7, 0.7], Is: [0.6, 0.6, 0.6]}
    material: {Ka: [0.35, 0.35, 0.2], Kd: [0.7, 0.25, 0.5], Ks: [0.5, 0.9, 0.9], shininess: 8}
    frames:
      count: 16
      pass: 0.875
      light_orbit: {radius: 2.9, height: 1.5}

  - name: hidden_light_path
    tests: "Hidden until the deadline: the light moves along another path, given frame by frame, to check nothing was tuned to the visible orbits."
    points: 1
    hidden: true
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {scale: [1.0, 0.8, 1.0]}
    camera: {eye: [-2.0, 1.0, 2.8]}
    light: {position: [-0.5, -1.5, 2.5, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.7, 0.6], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.2, 0.4, 0.3], Kd: [0.5, 0.3, 0.7], Ks: [0.8, 0.8, 0.5], shininess: 20}
    frames:
      count: 8
      overrides:
        - {light: {position: [-0.5, -1.5, 2.5, 1.0]}}
        - {light: {position: [-2.0, -0.8, 1.8, 1.0]}}
        - {light: {position: [-2.6, 0.4, 0.2, 1.0]}}
        - {light: {position: [-1.6, 1.6, -1.4, 1.0]}}
        - {light: {position: [0.4, 2.2, -1.8, 1.0]}}
        - {light: {position: [2.0, 1.4, -0.4, 1.0]}}
        - {light: {position: [2.2, 0.0, 1.6, 1.0]}}
        - {light: {position: [0.8, -1.2, 2.6, 1.0]}}
