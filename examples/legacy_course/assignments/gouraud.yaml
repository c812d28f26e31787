# An example course in desktop GLSL 1.20 (OpenGL 2.1's shading language): attribute/varying, gl_FragColor,
# lighting computed once per vertex (Gouraud shading) and handed to the fragment shader in `varying vec4
# color`. The grader compiles it in a compatibility-profile context; the fixed-function state (gl_Vertex,
# gl_ModelViewMatrix, ftransform(), gl_LightSource, ...) is refused: the host sets exactly the uniforms below.
# Run its verbs with `grader --course examples/legacy_course`.
assignment: gouraud
title: Gouraud shading in GLSL 1.20
order: 1
summary: >
  Light each vertex with Blinn-Phong under a directional light and let the rasteriser interpolate the colour
  (Gouraud shading): lightAmbient·materialAmbient + max(n·l, 0)·lightDiffuse·materialDiffuse +
  max(n·h, 0)^materialShininess·lightSpecular·materialSpecular, in eye space, in the vertex shader.

interface:
  glsl: ["120", "110"]
  attributes: {vertexPosition: position, vertexNormal: normal}
  uniforms:
    modelViewMatrix: {type: mat4, value: model_view_matrix}
    projectionMatrix: {type: mat4, value: projection_matrix}
    normalMatrix: {type: mat3, value: normal_matrix}
    lightDirection: {type: vec3, value: light.position_eye, doc: "the direction *to* the light, in eye space (not unit length)"}
    lightAmbient: {type: vec4, value: light.Ia}
    lightDiffuse: {type: vec4, value: light.Id}
    lightSpecular: {type: vec4, value: light.Is}
    materialAmbient: {type: vec4, value: material.Ka}
    materialDiffuse: {type: vec4, value: material.Kd}
    materialSpecular: {type: vec4, value: material.Ks}
    materialShininess: {type: float, value: material.shininess}

defaults:
  resolution: [192, 192]
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}

scenes:
  - name: rotated_camera
    tests: "A camera off the z axis: shows whether the light direction is used as given, in eye space."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.6, 1.9, 1.8]}
    light: {position: [1.0, 2.0, 0.8, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.85, 0.85, 0.8], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.2, 0.3, 0.6], Kd: [0.7, 0.35, 0.2], Ks: [0.5, 0.5, 0.5], shininess: 24}

  - name: scaled_torus
    tests: "A torus squashed non-uniformly: shows whether normals go through normalMatrix and are normalised after it."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [-1.0, 1.5, 2.0, 0.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.85], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.3, 0.15, 0.1], Kd: [0.3, 0.7, 0.35], Ks: [0.6, 0.6, 0.7], shininess: 40}

  - name: coarse_sphere_close_up
    tests: "A coarse sphere seen close up and wide: shows whether the colour is lit per vertex (the highlight keeps the facets' shape) and whether v points to the eye from each vertex."
    points: 1
    mesh: {kind: uv_sphere, stacks: 10, slices: 14}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.5, 0.6, 2.2], fov_y: 70}
    light: {position: [0.3, 0.5, 1.0, 0.0], Ia: [0.15, 0.15, 0.15], Id: [0.75, 0.8, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.4, 0.3, 0.3], Kd: [0.6, 0.5, 0.3], Ks: [0.7, 0.7, 0.7], shininess: 12}
