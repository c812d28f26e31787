# An example course whose framework names its own files (phong.vert, phong.frag), hands the shader the
# directional light as the way its light travels (eye space) and paints its models: each vertex carries
# its colour, which the vertex shader reads as `in vec4 color` and passes on as the diffuse albedo.
# No lighting model is named: the reference solution alone decides. Run its verbs with
# `grader --course examples/travel_course` (or GRADER_HOME=examples/travel_course).
assignment: phong_travel
title: Phong shading of painted models under a travelling light
order: 1
summary: >
  Shade each fragment with Phong's model, the model's own vertex colour as its albedo c:
  ambient·c + max(n·l, 0)·lightColor·c + specular·lightColor·max(r·v, 0)^shininess, with r = reflect(-l, n).
  The light is directional and given as the way its light travels, in eye space (lightTravel): the vector
  towards the light is l = -lightTravel. Your files are phong.vert and phong.frag.

files: {vertex: phong.vert, fragment: phong.frag}

interface:
  glsl: ["330 core"]
  attributes: {position: position, normal: normal, color: color}
  uniforms:
    modelViewMatrix: {type: mat4, value: model_view_matrix}
    projectionMatrix: {type: mat4, value: projection_matrix}
    normalMatrix: {type: mat3, value: normal_matrix}
    lightTravel: {type: vec3, value: light.travel_eye,
                  doc: "the way the directional light's light travels, in eye space (a unit vector; l = -lightTravel)"}
    lightColor: {type: vec3, value: light.Id}
    ambient: {type: vec3, value: light.Ia}
    specular: {type: vec3, value: material.Ks}
    shininess: {type: float, value: material.shininess}

defaults:
  resolution: [192, 192]
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}

scenes:
  - name: painted_blob
    tests: "A model painted vertex by vertex, seen off the z axis: shows whether the albedo is the vertex colour and l points against the light's travel, in eye space."
    points: 2
    mesh: {kind: obj, file: models/blob.obj}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}]}
    camera: {eye: [2.2, 1.8, 2.4]}
    light: {position: [0.6, 1.0, 0.9, 0.0], Ia: [0.12, 0.12, 0.12], Id: [0.95, 0.95, 0.9]}
    material: {Ks: [0.35, 0.35, 0.35], shininess: 20}

  - name: scaled_torus
    tests: "A torus squashed non-uniformly, coloured by its normals: shows whether normals go through normalMatrix."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42, vertex_colors: by_normal}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [-1.0, 1.2, 1.5, 0.0], Ia: [0.1, 0.1, 0.1], Id: [0.9, 0.9, 0.9]}
    material: {Ks: [0.6, 0.6, 0.6], shininess: 60}

  - name: shiny_sphere
    tests: "A glossy sphere of one colour lit from the side: shows whether the highlight is Phong's r·v."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96, vertex_colors: [0.75, 0.3, 0.2]}
    camera: {eye: [0.3, 0.5, 3.5]}
    light: {position: [1.6, 0.9, 0.7, 0.0], Ia: [0.08, 0.08, 0.1], Id: [1.0, 1.0, 1.0]}
    material: {Ks: [0.8, 0.8, 0.8], shininess: 45}

  - name: painted_cube
    tests: "A cube whose corner normals swing across each face, coloured by position: shows whether the normal is normalised per fragment."
    points: 1
    mesh: {kind: cube, size: 1.6, vertex_colors: by_position}
    model: {rotate: [{axis: [0, 1, 0], degrees: 30}, {axis: [1, 0, 0], degrees: 20}]}
    camera: {eye: [-1.4, 1.5, 3.2]}
    light: {position: [0.8, 1.4, 1.2, 0.0], Ia: [0.1, 0.1, 0.1], Id: [0.9, 0.9, 0.9]}
    material: {Ks: [0.5, 0.5, 0.5], shininess: 12}
