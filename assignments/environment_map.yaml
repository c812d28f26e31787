# Environment mapping: Blinn-Phong mixed with the reflection of the surroundings, looked up in a cube map
# (the lecture's texmaterial_t cube map). Every scene is designed to make one family of mistakes visible
# (docs/accuracy.md has the mistake corpus and the margins each threshold was chosen from).
assignment: environment_map
title: Environment mapping
lighting_model: environment_map
order: 8
summary: >
  Shade each fragment with Blinn-Phong as in the first assignment and mix in the reflection of the surroundings:
  I = mix(blinn_phong, reflection, reflectivity) = (1 - reflectivity)·blinn_phong + reflectivity·reflection, with
  reflection = texture(env_map, r).rgb and r = reflect(-v, n), the ray from the eye to the fragment mirrored about the
  unit normal. The cube map is indexed by WORLD-space directions (its +y is the world's up), so r must be a
  world-space direction: shade in world space (the eye is at camera_position, not at the origin) or move an
  eye-space r back to world space with the inverse of the view matrix's rotation.

# The GLSL names the grader binds (docs/assignments.md): the lecture's interface plus the eye's world-space
# position, the material's reflectivity and the cube map.
interface:
  glsl: ["330 core"]
  attributes: {position: position, normal: normal}
  uniforms:
    model_matrix: {type: mat4, value: model_matrix}
    view_matrix: {type: mat4, value: view_matrix}
    projection_matrix: {type: mat4, value: projection_matrix}
    camera_position: {type: vec3, value: camera.position, doc: "the eye's position in world space"}
    light_position: {type: vec4, value: light.position}
    Ia: {type: vec4, value: light.Ia}
    Id: {type: vec4, value: light.Id}
    Is: {type: vec4, value: light.Is}
    Ka: {type: vec4, value: material.Ka}
    Kd: {type: vec4, value: material.Kd}
    Ks: {type: vec4, value: material.Ks}
    shininess: {type: float, value: material.shininess}
    reflectivity: {type: float, value: material.reflectivity, doc: "the reflection's weight in the mix: 0 Blinn-Phong only, 1 a mirror"}
    env_map:
      type: samplerCube
      value: textures.env_map
      doc: "the surroundings as a cube map, indexed by a world-space direction"

# The cube maps (docs/assignments.md, "Textures"): the procedural sky (ground below, zenith above, a hue
# towards each of +x, -x, +z, -z) and a room of six PNG faces (scripts/make_textures.py); both smooth,
# so no sub-pixel change of the raster moves a sharp edge.
textures:
  env_map: {procedural: sky, size: 64, filter: linear}

# accepted variants of the model solution (reference/solutions/environment_map/variants/NAME/): a scene passes
# when the render matches the model's reference or a variant's (docs/assignments.md, "Accepted variants")
variants:
  gated_specular: "the specular term zeroed where the light is behind the surface (l·n ≤ 0). The model leaves it ungated: with max(n·h, 0) alone a thin highlight can remain where l·n < 0."

defaults:
  resolution: [256, 256]
  points: 1
  camera: {eye: [0.0, 0.0, 3.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y: 40, near: 0.5, far: 20}
  # Calibrated (grader calibrate; docs/accuracy.md, "Normal and environment maps"): the corpus's 5 correct
  # variants fail 0.00 % of pixels (SSIM 1.0000; the gated one matches the gated_specular variant's references);
  # the weakest of its 19 mistakes fails 33.71 % at its strongest scene (specular_missing,
  # point_light_close_to_the_surface). Under python -m grader.robustness (+-0.5 px jitter, MSAA, fp16) correct
  # shaders stay at <= 0.39 % failing and SSIM >= 0.950 against the references they match, inside half the
  # limit and 0.02 above the floor.
  thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.90}
  partial_credit: {max_failing_fraction: 0.04, fraction: 0.5}

scenes:
  - name: rotated_camera_mirror
    tests: "A shiny sphere seen by a camera far off the z axis: shows whether the reflected ray is looked up in world space (not eye space), whether v comes from the eye's real position, and which way reflect() mirrors."
    points: 2
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [2.6, 1.9, 1.8]}
    light: {position: [1.0, 2.0, 0.6, 0.0], Ia: [0.3, 0.3, 0.3], Id: [0.9, 0.9, 0.85], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.15, 0.25, 0.6], Kd: [0.75, 0.35, 0.2], Ks: [0.5, 0.8, 0.5], shininess: 32, reflectivity: 0.65}

  - name: smooth_cube_room
    tests: "A cube whose corner normals are shared, in a room: the interpolated normal is far from unit length, so a reflection (and a highlight) from an unnormalised normal bends the wrong way on every face."
    points: 2
    mesh: {kind: cube, size: 1.5}
    model: {rotate: [{axis: [0, 1, 0], degrees: 35}, {axis: [1, 0, 0], degrees: 25}]}
    light: {position: [0.6, 0.9, 1.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.7, 0.7, 0.7], Is: [0.6, 0.6, 0.6]}
    material: {Ka: [0.35, 0.35, 0.2], Kd: [0.7, 0.25, 0.5], Ks: [0.5, 0.9, 0.9], shininess: 16, reflectivity: 0.7}
    textures:
      env_map: {cube: {px: textures/environment_map/room/px.png, nx: textures/environment_map/room/nx.png, py: textures/environment_map/room/py.png, ny: textures/environment_map/room/ny.png, pz: textures/environment_map/room/pz.png, nz: textures/environment_map/room/nz.png}, filter: linear}

  - name: squashed_torus
    tests: "A torus squashed non-uniformly: shows whether normals are moved to world space by the inverse transpose of the model matrix (the reflection follows the normal)."
    points: 2
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.42}
    model:
      rotate: [{axis: [1, 0, 0], degrees: 55}, {axis: [0, 0, 1], degrees: 25}]
      scale: [1.35, 0.45, 0.9]
    camera: {eye: [0.7, 1.7, 4.9]}
    light: {position: [-1.0, 1.5, 2.0, 0.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.85], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.3, 0.15, 0.1], Kd: [0.3, 0.7, 0.35], Ks: [0.7, 0.7, 0.9], shininess: 60, reflectivity: 0.45}

  - name: coarse_sphere_point_light
    tests: "A very coarse sphere in the room under a point light close by: shows whether l and the reflected ray are computed per fragment from a re-normalised normal, and whether the reflection is mixed with the right weight."
    points: 2
    mesh: {kind: uv_sphere, stacks: 6, slices: 8}
    model: {rotate: [{axis: [0, 1, 0], degrees: 20}]}
    camera: {eye: [-1.2, 0.9, 3.0]}
    light: {position: [0.9, 0.8, 1.6, 1.0], Ia: [0.25, 0.25, 0.25], Id: [0.8, 0.8, 0.8], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.3, 0.3, 0.3], Kd: [0.2, 0.5, 0.8], Ks: [0.9, 0.7, 0.3], shininess: 24, reflectivity: 0.4}
    textures:
      env_map: {cube: {px: textures/environment_map/room/px.png, nx: textures/environment_map/room/nx.png, py: textures/environment_map/room/py.png, ny: textures/environment_map/room/ny.png, pz: textures/environment_map/room/pz.png, nz: textures/environment_map/room/nz.png}, filter: linear}

  - name: trefoil_sky
    tests: "A knot loaded from an OBJ file under the sky: normals in every direction reflect the ground, the zenith and every horizon's hue."
    points: 1
    mesh: {kind: obj, file: models/trefoil.obj}
    model: {rotate: [{axis: [0, 1, 0], degrees: -30}], scale: [1.05, 1.05, 1.05]}
    camera: {eye: [-1.2, 1.4, 3.2]}
    light: {position: [1.5, 2.5, 2.0, 1.0], Ia: [0.2, 0.2, 0.25], Id: [0.8, 0.75, 0.7], Is: [0.8, 0.8, 0.8]}
    material: {Ka: [0.4, 0.2, 0.4], Kd: [0.8, 0.6, 0.2], Ks: [0.6, 0.6, 0.6], shininess: 24, reflectivity: 0.6}

  - name: wide_view_close_up
    tests: "A sphere seen close up with a wide field of view: v changes strongly across the surface, so a v that ignores where the eye is, or that points the wrong way, shows."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [-0.95, -0.35, 1.65], fov_y: 75}
    light: {position: [-2.2, -1.8, 0.9, 1.0], Ia: [0.15, 0.15, 0.15], Id: [0.75, 0.8, 0.9], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.5, 0.3, 0.3], Kd: [0.6, 0.6, 0.3], Ks: [0.5, 0.5, 0.9], shininess: 48, reflectivity: 0.55}

  - name: light_from_behind
    tests: "A directional light from almost straight behind the sphere, the camera in front: nearly all that is seen faces away from the light, so a specular or diffuse term that is not clamped at zero there (an abs(), or a normal flipped towards the light) lights it."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [0.5, 0.4, 3.5]}
    light: {position: [-0.3, 0.3, -1.6, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.3, 0.3, 0.45], Kd: [0.7, 0.5, 0.3], Ks: [1.0, 1.0, 1.0], shininess: 3, reflectivity: 0.15}

  - name: point_light_close_to_the_surface
    tests: "A bright point light half the sphere's radius off its surface: l turns quickly across the lit spot, and there the light is bright enough for the colour to be clipped at 1."
    points: 1
    mesh: {kind: uv_sphere, stacks: 48, slices: 96}
    camera: {eye: [0.3, 0.2, 3.6]}
    light: {position: [1.0, 0.6, 0.9, 1.0], Ia: [0.2, 0.2, 0.2], Id: [1.0, 1.0, 1.0], Is: [1.0, 1.0, 1.0]}
    material: {Ka: [0.3, 0.25, 0.2], Kd: [0.8, 0.6, 0.4], Ks: [0.8, 0.8, 0.8], shininess: 4, reflectivity: 0.25}

  - name: hidden_scaled_sphere
    tests: "Hidden until the deadline: a coarse scaled sphere in the room under another light, to check nothing was tuned to the visible scenes."
    points: 1
    hidden: true
    mesh: {kind: uv_sphere, stacks: 10, slices: 16}
    model: {scale: [1.0, 0.75, 1.2]}
    camera: {eye: [-2.4, 1.2, -2.2]}
    light: {position: [-0.5, 1.5, -2.5, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.7, 0.6], Is: [0.9, 0.9, 0.9]}
    material: {Ka: [0.2, 0.4, 0.3], Kd: [0.5, 0.3, 0.7], Ks: [0.8, 0.8, 0.5], shininess: 20, reflectivity: 0.6}
    textures:
      env_map: {cube: {px: textures/environment_map/room/px.png, nx: textures/environment_map/room/nx.png, py: textures/environment_map/room/py.png, ny: textures/environment_map/room/ny.png, pz: textures/environment_map/room/pz.png, nz: textures/environment_map/room/nz.png}, filter: linear}
