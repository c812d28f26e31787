# An example course in WebGL 2's style (GLSL ES 3.00, a_/u_ names, a struct light, vec3 colours):
# graded by the same grader with no Python of its own. Run its verbs with GRADER_HOME=examples/webgl_course.
assignment: blinn_phong_es
title: Blinn-Phong in GLSL ES (WebGL 2)
lighting_model: blinn_phong
order: 1
summary: >
  Shade each fragment with Blinn-Phong, written for WebGL 2: u_light.ambient·u_ka + max(l·n, 0)·u_light.diffuse·u_kd
  + pow(max(n·h, 0), u_shininess)·u_light.specular·u_ks. The host has already moved the light to eye space and gives
  the normal matrix; the point light's position is u_light.position.

interface:
  glsl: ["300 es"]
  attributes: {a_position: position, a_normal: normal}
  uniforms:
    u_model: {type: mat4, value: model_matrix}
    u_view: {type: mat4, value: view_matrix}
    u_proj: {type: mat4, value: projection_matrix}
    u_nmat: {type: mat3, value: normal_matrix}
    u_light.position: {type: vec3, value: light.position_eye, doc: "the point light's position in eye space"}
    u_light.ambient: {type: vec3, value: light.Ia}
    u_light.diffuse: {type: vec3, value: light.Id}
    u_light.specular: {type: vec3, value: light.Is}
    u_ka: {type: vec3, value: material.Ka}
    u_kd: {type: vec3, value: material.Kd}
    u_ks: {type: vec3, value: material.Ks}
    u_shininess: {type: float, value: material.shininess}

defaults:
  resolution: [192, 192]
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}

scenes:
  - name: rotated_camera
    tests: "A camera far off the z axis: shows whether the light and the surface meet in eye space."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.6, 1.9, 1.8]}
    light: {position: [1.5, 2.5, -0.8, 1.0], Ia: [0.3, 0.3, 0.3], Id: [0.9, 0.9, 0.85], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.15, 0.25, 0.6], Kd: [0.75, 0.35, 0.2], Ks: [0.5, 0.8, 0.5], shininess: 32}

  - name: scaled_torus
    tests: "A torus squashed non-uniformly: shows whether normals go through u_nmat (the inverse transpose)."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [-2.0, 2.5, 3.0, 1.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.85], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.3, 0.15, 0.1], Kd: [0.3, 0.7, 0.35], Ks: [0.7, 0.7, 0.9], shininess: 90}

  - name: close_light_wide_view
    tests: "A point light close by, a wide view close up: shows whether v points from the fragment to the eye."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [-0.95, -0.35, 1.65], fov_y: 75}
    light: {position: [-2.2, -1.8, 0.9, 1.0], Ia: [0.15, 0.15, 0.15], Id: [0.75, 0.8, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.5, 0.3, 0.3], Kd: [0.6, 0.6, 0.3], Ks: [0.5, 0.5, 0.9], shininess: 48}
