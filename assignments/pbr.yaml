# Physically based shading: the Cook-Torrance microfacet BRDF (GGX distribution, Smith-Schlick geometry,
# Schlick's Fresnel) with a metallic/roughness material, several lights, a Reinhard tone map and gamma 2.2.
# Every scene is designed to make one family of mistakes visible (docs/accuracy.md, "Physically based
# shading": the corpus and the margins).
#
# Light fields: position (world space, w = 0 directional, w = 1 point) and color, the light's radiance
# (a point light's at distance 1: it falls off as 1/d²). Material fields: base_color, metallic, roughness.
# The tone map and the gamma are the lighting model's options (grader/lighting.py, docs/assignments.md):
# the oracle reads them from here, as the handout prints them.
assignment: pbr
title: Physically based shading (Cook-Torrance)
lighting_model: {name: cook_torrance, tone_map: reinhard, gamma: 2.2}
order: 11
summary: |
  Shade each fragment with the Cook-Torrance microfacet BRDF over the first num_lights lights, in eye space as
  in the lecture: l from the fragment to the light (view_matrix · light_position[i]), v from the fragment to
  the eye, n the re-normalised normal, h = normalize(l + v).

  - **Specular.** D·G·F / (4·(n·l)·(n·v)): D is GGX with α = roughness² (the artist's roughness is squared),
    G is Smith-Schlick with k = (roughness + 1)²/8 (the k for direct lights, not image-based lighting's
    α/2), F is Schlick's (1 − h·v)^5 from **h·v** (the microfacet's normal is h), with
    F0 = mix(vec3(0.04), base_color, metallic): a dielectric reflects 4 %, a metal its own colour. Use the
    separable Smith-Schlick G given here: the height-correlated Smith-GGX (Heitz 2014) is also
    textbook-correct, but it is another G, not another way of writing this one: it changes the picture
    most where light or view graze the surface (over half of the glossy floor's pixels), so the course
    grades the one it teaches and does not accept the other.
  - **Diffuse.** Lambert's base_color/π, scaled by kd = (1 − F)·(1 − metallic): what the surface does not
    reflect specularly enters it, and a metal has no diffuse term.
  - **Lights.** Each term is multiplied by the light's radiance and by n·l (only lights with n·l > 0
    contribute); a directional light's radiance is light_color[i], a point light's light_color[i] / d²,
    d the distance to the light. Add the ambient term ambient · base_color once.
  - **Output.** The sum goes above 1: tone-map it with Reinhard, c / (1 + c) per channel, then encode it
    for the screen with gamma 2.2, pow(c, vec3(1.0 / 2.2)): the framebuffer stores what you write.

# The GLSL names the grader binds (docs/assignments.md): the lecture's names for the matrices and lights,
# the metallic/roughness material.
interface:
  glsl: ["330 core"]
  attributes: {position: position, normal: normal}
  uniforms:
    model_matrix: {type: mat4, value: model_matrix}
    view_matrix: {type: mat4, value: view_matrix}
    projection_matrix: {type: mat4, value: projection_matrix}
    num_lights: {type: int, value: num_lights}
    light_position: {type: vec4, count: 4, value: "lights[i].position",
                     doc: "position of light i in **world** space; w = 0 directional (xyz points to the light), w = 1 point"}
    light_color: {type: vec3, count: 4, value: "lights[i].color",
                  doc: "radiance of light i (a point light's at distance 1: divide by d²)"}
    ambient: {type: vec3, value: uniforms.ambient, doc: "the ambient light: add ambient · base_color once"}
    base_color: {type: vec3, value: material.base_color, doc: "the albedo of a dielectric, F0 of a metal (linear)"}
    metallic: {type: float, value: material.metallic, doc: "0 a dielectric, 1 a metal; F0 = mix(vec3(0.04), base_color, metallic)"}
    roughness: {type: float, value: material.roughness, doc: "perceptual roughness: α = roughness²"}
  # array slots past num_lights hold a bright magenta decoy, not zeros: a loop to the array's end must show
  unused_light: {position: [0.0, 2.5, 1.0, 1.0], color: [8.0, 0.0, 8.0]}

defaults:
  resolution: [256, 256]
  points: 1
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  uniforms: {ambient: [0.03, 0.03, 0.03]}
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}
  partial_credit: {max_failing_fraction: 0.04, fraction: 0.5}

scenes:
  - name: gold_sphere_rotated_camera
    tests: "A polished gold sphere seen from off the z axis under a directional and a point light: a metal's highlights take its own colour (F0 mixed by metallic), their size shows α = roughness squared, and it has no diffuse term; the lights are brought to eye space."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.4, 1.6, 2.2]}
    lights:
      - {position: [1.2, 1.8, -0.4, 0.0], color: [2.5, 2.4, 2.2]}
      - {position: [-1.5, 0.8, 2.0, 1.0], color: [6.0, 6.0, 7.0]}
    material: {base_color: [1.0, 0.71, 0.29], metallic: 1.0, roughness: 0.35}

  - name: plastic_rim_lit_from_behind
    tests: "A red plastic sphere lit from behind and above, with a dim light in front: at the rim the Fresnel term, computed from h·v, brightens the reflection; the side facing away from the back light gets nothing from it."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [0.3, 0.4, 3.4]}
    lights:
      - {position: [-0.4, 1.2, -2.0, 0.0], color: [5.0, 5.0, 5.0]}
      - {position: [0.8, 0.3, 1.0, 0.0], color: [0.6, 0.6, 0.6]}
    material: {base_color: [0.7, 0.1, 0.08], metallic: 0.0, roughness: 0.5}

  - name: smooth_plastic_close_point_light
    tests: "A smooth white plastic sphere with a point light close to its surface: the light's 1/d² fall-off across the sphere, and the highlight's brightness the 4(n·l)(n·v) denominator."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.9, 3.3]}
    lights:
      - {position: [0.55, 0.6, 1.25, 1.0], color: [2.0, 2.0, 2.0]}
    material: {base_color: [0.8, 0.8, 0.8], metallic: 0.0, roughness: 0.3}

  - name: coarse_copper_sphere
    tests: "A very coarse copper sphere under a point light: the shading follows the reference only if the interpolated normal is re-normalised per fragment."
    points: 1
    mesh: {kind: uv_sphere, stacks: 6, slices: 8}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.9, 3.3]}
    lights:
      - {position: [0.9, 0.8, 1.6, 1.0], color: [8.0, 8.0, 8.0]}
    material: {base_color: [0.95, 0.64, 0.54], metallic: 1.0, roughness: 0.45}

  - name: scaled_torus_two_lights
    tests: "A blue plastic torus squashed non-uniformly under a directional and a bright point light: normals by the inverse transpose of the model-view matrix (the normal matrix); the bright sum is tone-mapped once, then gamma-encoded."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    lights:
      - {position: [-1.0, 1.5, 2.0, 0.0], color: [3.0, 3.0, 3.0]}
      - {position: [2.0, -1.0, 2.0, 1.0], color: [10.0, 8.0, 6.0]}
    material: {base_color: [0.1, 0.3, 0.8], metallic: 0.0, roughness: 0.3}

  - name: trefoil_three_lights
    tests: "A half-metallic knot (metallic 0.6) under three lights: F0 and the diffuse weight both depend on metallic, and every light's term is summed."
    points: 1
    mesh: {kind: obj, file: models/trefoil.obj}
    model: {rotate: [{axis: [0, 1, 0], degrees: -30}], scale: [1.05, 1.05, 1.05]}
    camera: {eye: [-0.8, 1.4, 3.6]}
    lights:
      - {position: [1.5, 2.5, 2.0, 1.0], color: [12.0, 11.0, 10.0]}
      - {position: [-1.0, 0.5, 1.0, 0.0], color: [1.2, 1.4, 1.8]}
      - {position: [0.0, -2.0, -1.5, 1.0], color: [6.0, 5.0, 4.0]}
    material: {base_color: [0.9, 0.5, 0.3], metallic: 0.6, roughness: 0.6}

  - name: rough_plastic_side_light
    tests: "A rough green plastic sphere lit from the side and behind: most of it faces away from the light and gets only the ambient term; the lit crescent shows the n·l factor and the diffuse divided by π."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [0.5, 0.4, 3.4]}
    lights:
      - {position: [-1.5, 0.8, -0.3, 0.0], color: [4.0, 4.0, 4.0]}
    material: {base_color: [0.2, 0.6, 0.25], metallic: 0.0, roughness: 0.8}

  - name: silver_cube_wide_view
    tests: "A smooth-cornered silver cube seen close up with a wide field of view: the view vector from the fragment to the eye moves the highlights across its faces."
    points: 1
    mesh: {kind: cube, size: 1.5}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}, {axis: [1, 0, 0], degrees: 25}]}
    camera: {eye: [0.35, 0.45, 2.6], fov_y: 70}
    lights:
      - {position: [0.6, 0.9, 1.0, 0.0], color: [3.0, 3.0, 3.0]}
    material: {base_color: [0.95, 0.93, 0.88], metallic: 1.0, roughness: 0.25}

  - name: glossy_floor_against_the_light
    tests: "A glossy dark floor seen from low down, lit from low behind it: against the light the Fresnel term, computed from h·v and not n·v, makes the floor reflect far more than the 4 % of a dielectric seen head-on."
    points: 2
    mesh: {kind: box, size: 1.0}
    model: {scale: [4.0, 0.2, 4.0]}
    camera: {eye: [0.0, 0.75, 3.6], target: [0.0, 0.0, 0.0], fov_y: 50}
    lights:
      - {position: [0.3, 0.45, -1.2, 0.0], color: [4.0, 4.0, 4.0]}
    material: {base_color: [0.25, 0.3, 0.35], metallic: 0.0, roughness: 0.4}
    # the floor's edges run across the whole frame: a half-pixel vertical jitter (python -m grader.robustness)
    # drops a correct render's SSIM to 0.9174 at 0.16 % failing pixels; 0.88 keeps the 0.02 margin (the gate
    # decides: every mistake this scene catches fails 35.6 % of its pixels or more)
    thresholds: {min_ssim: 0.88}

  - name: hidden_moved_lights
    tests: "Hidden until the deadline: lights and material changed, to check nothing was tuned to the visible scenes."
    points: 1
    hidden: true
    mesh: {kind: uv_sphere, stacks: 24, slices: 32}
    model: {scale: [1.0, 0.8, 1.0]}
    camera: {eye: [-2.0, 1.0, 2.8]}
    lights:
      - {position: [-0.5, -1.5, 2.5, 1.0], color: [9.0, 8.0, 7.0]}
      - {position: [1.0, 1.0, 0.9, 0.0], color: [1.5, 1.5, 1.5]}
    material: {base_color: [0.6, 0.6, 0.65], metallic: 0.3, roughness: 0.4}
