# An example course whose host program does the transforms: it hands the shader the light already in
# eye space (light_in_eye_space) and a white light, and names the material ka, kd, ks, s. No lighting
# model is named: the reference solution alone decides. Run its verbs with GRADER_HOME=examples/eye_space_course.
assignment: phong_eye
title: Phong shading with a host-computed eye-space light
order: 1
summary: >
  Shade each fragment with Phong's model under a white light: ka + kd·max(n·l, 0) + ks·max(r·v, 0)^s, where
  r = reflect(-l, n). The light arrives in eye space (light_in_eye_space), the normal matrix is given.

interface:
  glsl: ["330 core"]    # "#version 330" means the same
  attributes: {vertex_position: position, vertex_normal: normal}
  uniforms:
    modelview: {type: mat4, value: model_view_matrix}
    projection: {type: mat4, value: projection_matrix}
    normal_matrix: {type: mat3, value: normal_matrix}
    light_in_eye_space: {type: vec3, value: light.position_eye, doc: "the point light's position in eye space"}
    ka: {type: vec3, value: material.Ka}
    kd: {type: vec3, value: material.Kd}
    ks: {type: vec3, value: material.Ks}
    s: {type: float, value: material.shininess}

defaults:
  resolution: [192, 192]
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}

scenes:
  - name: rotated_camera
    tests: "A camera off the z axis: the light must be used as given, in eye space."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.6, 1.9, 1.8]}
    light: {position: [1.5, 2.5, -0.8, 1.0]}
    material: {Ka: [0.1, 0.12, 0.25], Kd: [0.6, 0.3, 0.2], Ks: [0.4, 0.5, 0.4], shininess: 24}

  - name: scaled_trefoil
    tests: "The trefoil model squashed non-uniformly: shows whether normals go through normal_matrix."
    points: 2
    mesh: {kind: obj, file: models/trefoil.obj}
    model: {rotate: [{axis: [0, 1, 0], degrees: -30}], scale: [1.3, 0.7, 1.0]}
    camera: {eye: [-0.8, 1.4, 3.6]}
    light: {position: [1.5, 2.5, 2.0, 1.0]}
    material: {Ka: [0.15, 0.08, 0.15], Kd: [0.55, 0.4, 0.15], Ks: [0.35, 0.35, 0.35], shininess: 16}

  - name: close_light
    tests: "A point light close to a coarse sphere: shows whether l and r are computed per fragment."
    points: 1
    mesh: {kind: uv_sphere, stacks: 8, slices: 12}
    camera: {eye: [0.4, 0.9, 3.3]}
    light: {position: [0.9, 0.8, 1.6, 1.0]}
    material: {Ka: [0.12, 0.12, 0.12], Kd: [0.2, 0.45, 0.7], Ks: [0.5, 0.4, 0.2], shininess: 10}
