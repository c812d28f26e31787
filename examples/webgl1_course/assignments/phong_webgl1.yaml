# An example course in WebGL 1's style: GLSL ES 1.00 written with no #version line, attribute/varying,
# gl_FragColor, `precision mediump float;`, and the names of the classic WebGL 1 lessons (aVertexPosition,
# uMVMatrix, uPMatrix, uNMatrix, uPointLightingLocation, ...). Graded by the same grader with no Python of its
# own. Run its verbs with `grader --course examples/webgl1_course`.
assignment: phong_webgl1
title: Per-fragment Phong lighting in WebGL 1
order: 1
summary: >
  Light each fragment with Phong's model and a point light, written for WebGL 1 (GLSL ES 1.00):
  uMaterialColor·(uAmbientColor + max(n·l, 0)·uPointLightingDiffuseColor) + max(r·e, 0)^uMaterialShininess ·
  uPointLightingSpecularColor, r = reflect(-l, n), in eye space. The host gives the light's position in eye space.

interface:
  glsl: ["100"]    # GLSL ES 1.00: "#version 100", or no #version line at all
  attributes: {aVertexPosition: position, aVertexNormal: normal}
  uniforms:
    uMVMatrix: {type: mat4, value: model_view_matrix}
    uPMatrix: {type: mat4, value: projection_matrix}
    uNMatrix: {type: mat3, value: normal_matrix}
    uAmbientColor: {type: vec3, value: light.Ia}
    uPointLightingLocation: {type: vec3, value: light.position_eye, doc: "the point light's position in eye space"}
    uPointLightingDiffuseColor: {type: vec3, value: light.Id}
    uPointLightingSpecularColor: {type: vec3, value: light.Is}
    uMaterialColor: {type: vec3, value: material.Kd}
    uMaterialShininess: {type: float, value: material.shininess}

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
    light: {position: [1.5, 2.5, -0.8, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.75], Is: [0.9, 0.9, 0.9]}
    material: {Kd: [0.75, 0.35, 0.2], shininess: 24}

  - name: scaled_torus
    tests: "A torus squashed non-uniformly: shows whether normals go through uNMatrix (the inverse transpose)."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [-2.0, 2.5, 3.0, 1.0], Ia: [0.25, 0.25, 0.25], Id: [0.8, 0.8, 0.8], Is: [0.7, 0.7, 0.8]}
    material: {Kd: [0.3, 0.7, 0.35], shininess: 60}

  - name: close_light_wide_view
    tests: "A point light close by, a wide view close up: shows whether l points from the fragment to the light and e from the fragment to the eye."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [-0.95, -0.35, 1.65], fov_y: 75}
    light: {position: [-1.6, -1.2, 0.9, 1.0], Ia: [0.15, 0.15, 0.15], Id: [0.75, 0.8, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Kd: [0.6, 0.6, 0.3], shininess: 32}
