# Attenuation and spotlights: the lecture's distance attenuation for point lights ("inversely scaling with the
# square of distances"), written as OpenGL's 1/(kc + kl·d + kq·d²), and a spotlight with a cone and an exponent
# fall-off (OpenGL's spot cutoff and spot exponent), on Blinn-Phong over several lights.
# Every scene is designed to make one family of mistakes visible (docs/accuracy.md has the corpus and margins).
#
# Light fields (every light gives all of them):
#   attenuation: [kc, kl, kq]      the light's diffuse and specular terms are divided by kc + kl·d + kq·d²
#   spot_direction: [x, y, z]      the cone's axis, pointing away from the light, in WORLD space, not unit length
#   spot_cutoff: DEGREES           the cone's half-angle in degrees (uploaded as given: the shader takes the
#                                  cosine); 180 = no cone, a point light (OpenGL's convention)
#   spot_exponent: e               the fall-off inside the cone, (−l·s)^e; unused by a point light
# Every kc is >= 1, so att <= 1 and a correct render never exceeds the sum of its colour terms (grader stress).
assignment: attenuation
title: Attenuation and spotlights
lighting_model: attenuation
order: 5
summary: |
  Blinn-Phong summed over the first num_lights lights, as in the several-lights assignment, but every light now
  weakens with distance and may be a spotlight. For each light i:

  - **Attenuation.** Its diffuse and specular terms are multiplied by att = 1 / (kc + kl·d + kq·d²), with
    (kc, kl, kq) = attenuation[i] and d the distance from the fragment to the light. Measure it with both
    positions in one space: eye space, as in the lecture (view_matrix · light_position[i] and the fragment's
    eye-space position).
  - **Spotlight.** They are also multiplied by the spot factor. A light with spot_cutoff = 180 is a point light:
    its factor is 1 in every direction. Otherwise s = normalize(mat3(view_matrix) · spot_direction[i]) (given in
    world space and not unit length), and the cone holds the fragments with −l·s ≥ cos(radians(spot_cutoff[i])):
    spot_cutoff is an angle in degrees, so compare cosines. Inside the cone the factor is
    (−l·s)^spot_exponent[i]; outside it is exactly 0, a hard edge: no diffuse, no specular, and no exponent
    fall-off reaching past the cone.
  - **Ambient.** Ka·Ia[i] is added as it is: neither attenuated nor cut off by the cone, so a fragment outside
    every cone still shows the ambient colour.

  Every light is a point light or a spotlight (w = 1).

# The GLSL names the grader binds (docs/assignments.md): the lecture's names plus the new light fields.
interface:
  glsl: ["330 core"]
  attributes: {position: position, normal: normal}
  uniforms:
    model_matrix: {type: mat4, value: model_matrix}
    view_matrix: {type: mat4, value: view_matrix}
    projection_matrix: {type: mat4, value: projection_matrix}
    num_lights: {type: int, value: num_lights}
    light_position: {type: vec4, count: 4, value: "lights[i].position",
                     doc: "position of light i in **world** space; w = 1 (every light is a point light or a spotlight)"}
    Ia: {type: vec4, count: 4, value: "lights[i].Ia", doc: "ambient colour of light i (not attenuated, no cone)"}
    Id: {type: vec4, count: 4, value: "lights[i].Id"}
    Is: {type: vec4, count: 4, value: "lights[i].Is"}
    attenuation: {type: vec3, count: 4, value: "lights[i].attenuation",
                  doc: "(kc, kl, kq) of light i: its diffuse and specular terms are divided by kc + kl·d + kq·d², d the distance from the fragment to the light (kc ≥ 1 here)"}
    spot_direction: {type: vec3, count: 4, value: "lights[i].spot_direction",
                     doc: "the axis of light i's cone, pointing away from the light, in **world** space and not unit length: rotate it with mat3(view_matrix), then normalise"}
    spot_cutoff: {type: float, count: 4, value: "lights[i].spot_cutoff",
                  doc: "half-angle of light i's cone in **degrees** (between 0 and 90): inside when −l·s ≥ cos(radians(spot_cutoff)); exactly 180 for a point light (spot factor 1)"}
    spot_exponent: {type: float, count: 4, value: "lights[i].spot_exponent",
                    doc: "fall-off inside light i's cone: the spot factor is (−l·s)^spot_exponent (0: none); not used by a point light"}
    Ka: {type: vec4, value: material.Ka}
    Kd: {type: vec4, value: material.Kd}
    Ks: {type: vec4, value: material.Ks}
    shininess: {type: float, value: material.shininess}
  # array slots past num_lights hold a bright decoy, not zeros: a loop to the array's end must show
  unused_light: {position: [0.0, 2.5, 1.0, 1.0], Ia: [0.25, 0.0, 0.25], Id: [0.6, 0.0, 0.6], Is: [0.6, 0.6, 0.0],
                 attenuation: [1.0, 0.0, 0.0], spot_direction: [0.0, -1.0, 0.0], spot_cutoff: 180, spot_exponent: 0}

defaults:
  resolution: [256, 256]
  points: 1
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  # Calibrated (grader calibrate; docs/accuracy.md, "The attenuation assignment"): the corpus's correct variants
  # fail 0.00 % of pixels (SSIM >= 0.9996); the weakest of its 27 mistakes fails 20.14 % at its strongest scene.
  # Simulated driver differences (python -m grader.robustness) move the hard cone edges: correct shaders reach
  # 0.15 % failing and SSIM 0.941 at worst, inside the 0.5 % / +0.02 margins; every mistake stays caught.
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}
  partial_credit: {max_failing_fraction: 0.04, fraction: 0.5}

# accepted variants of the model solution (reference/solutions/attenuation/variants/NAME/): a scene passes
# when the render matches the model's reference or a variant's (docs/assignments.md, "Accepted variants")
variants:
  gated_specular: "each light's specular term zeroed where that light is behind the surface (l·n ≤ 0). The model leaves it ungated: with max(n·h, 0) alone a thin highlight can remain where l·n < 0."

scenes:
  - name: point_light_falloff
    tests: "One point light close to a sphere seen from off the z axis: the near side is lit much more than the far side, which shows the whole 1/(kc + kl·d + kq·d²) with d measured from the light, in one space."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.4, 1.5, 2.3]}
    lights:
      - {position: [1.2, 1.1, 1.3, 1.0], Ia: [0.15, 0.15, 0.15], Id: [1.0, 0.95, 0.9], Is: [1.0, 1.0, 1.0],
         attenuation: [1.0, 0.3, 0.6], spot_direction: [0.0, 0.0, -1.0], spot_cutoff: 180, spot_exponent: 0}
    material: {Ka: [0.4, 0.3, 0.3], Kd: [0.8, 0.6, 0.4], Ks: [0.6, 0.6, 0.6], shininess: 24}

  - name: two_point_lights_ambient
    tests: "Two point lights with strong ambient colours on a torus: the shadowed parts show whether the ambient term was left unattenuated, and each light has its own attenuation."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 60}, {axis: [0, 0, 1], degrees: -20}]
    camera: {eye: [0.5, 1.6, 4.2]}
    lights:
      - {position: [1.6, 1.4, 1.2, 1.0], Ia: [0.35, 0.3, 0.25], Id: [1.0, 0.85, 0.7], Is: [0.9, 0.8, 0.7],
         attenuation: [1.0, 0.5, 0.25], spot_direction: [0.0, 1.0, 0.0], spot_cutoff: 180, spot_exponent: 0}
      - {position: [-1.8, -0.6, 1.4, 1.0], Ia: [0.1, 0.15, 0.3], Id: [0.4, 0.6, 1.0], Is: [0.5, 0.6, 0.9],
         attenuation: [1.5, 0.0, 0.4], spot_direction: [0.0, 1.0, 0.0], spot_cutoff: 180, spot_exponent: 0}
    material: {Ka: [0.6, 0.6, 0.6], Kd: [0.8, 0.7, 0.7], Ks: [0.5, 0.5, 0.5], shininess: 40}

  - name: spotlight_floor
    tests: "A spotlight shining down on a floor seen from above: the cone's elliptic footprint shows its hard edge, its exponent fall-off, a cutoff compared as a cosine, and the spot direction rotated into eye space."
    points: 2
    mesh: {kind: box, size: 1.0}
    model: {scale: [4.0, 0.2, 4.0]}
    camera: {eye: [0.3, 3.0, 3.4], target: [0.0, 0.0, 0.2], fov_y: 55}
    lights:
      - {position: [1.0, 2.0, 1.0, 1.0], Ia: [0.2, 0.2, 0.22], Id: [1.0, 1.0, 0.9], Is: [0.8, 0.8, 0.8],
         attenuation: [1.0, 0.15, 0.08], spot_direction: [-0.6, -1.9, -0.6], spot_cutoff: 25, spot_exponent: 5}
    material: {Ka: [0.3, 0.3, 0.35], Kd: [0.7, 0.7, 0.6], Ks: [0.4, 0.4, 0.4], shininess: 16}

  - name: spotlight_sphere_exponent
    tests: "A narrow spotlight with a high exponent on a sphere, and a dim point light from below: shows the exponent fall-off inside the cone and that nothing of the spotlight reaches outside it."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [-2.2, 1.2, 2.6]}
    lights:
      - {position: [0.4, 2.6, 1.8, 1.0], Ia: [0.08, 0.08, 0.08], Id: [1.0, 0.9, 0.7], Is: [1.0, 1.0, 0.9],
         attenuation: [1.0, 0.1, 0.05], spot_direction: [-0.5, -2.4, -1.4], spot_cutoff: 12, spot_exponent: 40}
      - {position: [-2.0, -1.2, 1.5, 1.0], Ia: [0.05, 0.05, 0.08], Id: [0.3, 0.35, 0.5], Is: [0.3, 0.3, 0.4],
         attenuation: [1.0, 0.2, 0.1], spot_direction: [1.0, 0.0, 0.0], spot_cutoff: 180, spot_exponent: 2}
    material: {Ka: [0.5, 0.5, 0.6], Kd: [0.75, 0.55, 0.45], Ks: [0.6, 0.6, 0.6], shininess: 32}

  - name: spot_and_point_trefoil
    tests: "A spotlight and a point light on a non-convex OBJ model: the point light (spot_cutoff 180) shines in every direction while the spotlight's hard cone edge cuts across the model."
    points: 2
    mesh: {kind: obj, file: models/trefoil.obj}
    model: {rotate: [{axis: [0, 1, 0], degrees: -30}], scale: [1.05, 1.05, 1.05]}
    camera: {eye: [-0.8, 1.4, 3.6]}
    lights:
      - {position: [1.6, 2.2, 1.8, 1.0], Ia: [0.08, 0.06, 0.06], Id: [1.0, 0.8, 0.6], Is: [0.9, 0.8, 0.7],
         attenuation: [1.0, 0.05, 0.05], spot_direction: [-1.9, -1.8, -1.8], spot_cutoff: 20, spot_exponent: 2}
      - {position: [-1.8, 0.4, 1.6, 1.0], Ia: [0.06, 0.08, 0.1], Id: [0.5, 0.7, 1.0], Is: [0.6, 0.7, 0.9],
         attenuation: [1.0, 0.4, 0.3], spot_direction: [0.0, 1.0, 0.0], spot_cutoff: 180, spot_exponent: 1}
    material: {Ka: [0.6, 0.5, 0.6], Kd: [0.85, 0.75, 0.7], Ks: [0.6, 0.6, 0.6], shininess: 24}

  - name: coarse_sphere_close_spot
    tests: "A spotlight right next to a very coarse sphere: shows the normal re-normalised per fragment and l, d and the cone computed per fragment, not per vertex."
    points: 1
    mesh: {kind: uv_sphere, stacks: 6, slices: 8}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [0.4, 0.9, 3.3]}
    lights:
      - {position: [0.55, 0.6, 1.15, 1.0], Ia: [0.12, 0.12, 0.12], Id: [1.0, 1.0, 1.0], Is: [0.9, 0.9, 0.9],
         attenuation: [1.0, 0.5, 2.0], spot_direction: [-0.5, -0.5, -1.2], spot_cutoff: 38, spot_exponent: 3}
    material: {Ka: [0.3, 0.3, 0.3], Kd: [0.2, 0.5, 0.8], Ks: [0.9, 0.7, 0.3], shininess: 12}

  - name: scaled_torus_spot
    tests: "A torus squashed non-uniformly under a spotlight and a point light: normals by the inverse transpose of the model-view matrix, lights and spot direction in eye space."
    points: 1
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    lights:
      - {position: [-1.5, 2.5, 2.5, 1.0], Ia: [0.1, 0.08, 0.06], Id: [1.0, 0.9, 0.8], Is: [0.9, 0.9, 0.9],
         attenuation: [1.0, 0.1, 0.04], spot_direction: [1.2, -2.2, -2.0], spot_cutoff: 18, spot_exponent: 4}
      - {position: [2.0, -1.0, 2.0, 1.0], Ia: [0.05, 0.08, 0.1], Id: [0.4, 0.6, 0.8], Is: [0.5, 0.6, 0.7],
         attenuation: [1.0, 0.2, 0.15], spot_direction: [0.0, 0.0, -1.0], spot_cutoff: 180, spot_exponent: 0}
    material: {Ka: [0.4, 0.3, 0.3], Kd: [0.4, 0.75, 0.45], Ks: [0.7, 0.7, 0.9], shininess: 60}

  - name: point_light_behind_bright_front
    tests: "A point light behind the sphere, the camera in front, and a bright point light in front whose lit sum goes above 1: the side the back light cannot reach gets no diffuse or specular from it (no abs() or flipped normal lighting it), and the bright sum is clipped by the screen."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [0.5, 0.4, 3.5]}
    lights:
      - {position: [-0.9, 0.7, -3.0, 1.0], Ia: [0.1, 0.1, 0.12], Id: [1.0, 0.9, 0.8], Is: [1.0, 1.0, 1.0],
         attenuation: [1.0, 0.0, 0.02], spot_direction: [0.0, 0.0, -1.0], spot_cutoff: 180, spot_exponent: 0}
      - {position: [-1.4, 1.6, 2.2, 1.0], Ia: [0.1, 0.1, 0.1], Id: [0.9, 0.9, 0.9], Is: [1.0, 1.0, 1.0],
         attenuation: [1.0, 0.0, 0.03], spot_direction: [0.0, 0.0, -1.0], spot_cutoff: 180, spot_exponent: 0}
    material: {Ka: [0.4, 0.35, 0.35], Kd: [0.9, 0.75, 0.55], Ks: [0.9, 0.9, 0.9], shininess: 4}

  - name: hidden_spots_and_point
    tests: "Hidden until the deadline: two spotlights and a point light in other places, to check nothing was tuned to the visible scenes."
    points: 1
    hidden: true
    mesh: {kind: uv_sphere, stacks: 12, slices: 16}
    model: {scale: [1.0, 0.8, 1.0]}
    camera: {eye: [-2.0, 1.0, 2.8]}
    lights:
      - {position: [-0.5, -1.5, 2.5, 1.0], Ia: [0.06, 0.06, 0.06], Id: [0.9, 0.8, 0.7], Is: [0.9, 0.9, 0.9],
         attenuation: [1.0, 0.2, 0.1], spot_direction: [0.4, 1.2, -2.0], spot_cutoff: 32, spot_exponent: 6}
      - {position: [1.0, 1.0, 0.9, 1.0], Ia: [0.1, 0.05, 0.05], Id: [0.9, 0.5, 0.5], Is: [0.6, 0.5, 0.5],
         attenuation: [1.2, 0.3, 1.0], spot_direction: [0.0, 0.0, 1.0], spot_cutoff: 180, spot_exponent: 0}
      - {position: [0.0, 2.5, 0.5, 1.0], Ia: [0.04, 0.06, 0.08], Id: [0.5, 0.7, 0.9], Is: [0.6, 0.7, 0.8],
         attenuation: [1.0, 0.0, 0.3], spot_direction: [0.0, -1.0, -0.1], spot_cutoff: 15, spot_exponent: 1}
    material: {Ka: [0.5, 0.6, 0.5], Kd: [0.8, 0.6, 0.9], Ks: [0.8, 0.8, 0.5], shininess: 20}
