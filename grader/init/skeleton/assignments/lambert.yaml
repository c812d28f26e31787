# An example assignment, written by `grader init`: per-fragment diffuse (Lambert) lighting.
# Edit it, or copy it for your own assignments; docs/assignments.md in the grader's repository describes
# every key. After an edit: `grader reference build`, then `grader calibrate` (with GRADER_HOME set to this
# course folder).
assignment: lambert
title: Diffuse (Lambert) shading
order: 1
# files: {vertex: lambert.vert, fragment: lambert.frag}   # optional: the shaders' file names (default shader.*)
summary: >
  Light each fragment with an ambient term and Lambert's diffuse term, u_ambient·u_kd + max(l·n, 0)·u_light.color·u_kd,
  with l and n in eye space.

# The GLSL names this course uses. Scenes below set the values; the grader uploads them under these names.
interface:
  glsl: ["330 core"]
  attributes: {a_position: position, a_normal: normal}    # streams: position normal texcoord tangent color
  uniforms:
    u_model: {type: mat4, value: model_matrix}
    u_view: {type: mat4, value: view_matrix}
    u_projection: {type: mat4, value: projection_matrix}
    u_light.position: {type: vec4, value: light.position_eye, doc: "light position in eye space (w = 0: a direction)"}
    u_light.color: {type: vec3, value: light.Id}
    u_ambient: {type: vec3, value: light.Ia}
    u_kd: {type: vec3, value: material.Kd}

defaults:
  resolution: [256, 256]
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}

scenes:
  - name: rotated_camera
    tests: "A camera off the z axis: shows whether the light is used in eye space."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.6, 1.9, 1.8]}
    light: {position: [1.0, 2.0, -0.6, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.9, 0.9, 0.85]}
    material: {Kd: [0.75, 0.35, 0.2]}

  - name: coarse_point_light
    tests: "A coarse sphere and a point light close by: shows whether the normal is re-normalised per fragment."
    points: 2
    mesh: {kind: uv_sphere, stacks: 6, slices: 8}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.9, 3.3]}
    light: {position: [0.9, 0.8, 1.6, 1.0], Ia: [0.15, 0.15, 0.15], Id: [0.8, 0.8, 0.8]}
    material: {Kd: [0.2, 0.5, 0.8]}

  - name: scaled_torus
    tests: "A torus squashed non-uniformly: shows whether normals use the inverse transpose."
    points: 1
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [-1.0, 1.5, 2.0, 0.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.85]}
    material: {Kd: [0.3, 0.7, 0.35]}
