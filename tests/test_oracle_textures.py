"""The oracle samples textures as GL does (grader/sampling.py): fixed-point 2D filtering, seamless cube maps.

A probe course in a temporary folder draws random textures magnified and minified, its
"solution" writing the sampled texel itself; the worker renders it in float (no 8-bit
rounding of the output) and the oracle samples the same texels at its own interpolated
coordinates. Random texels make every filtering rule visible: a weight off by 1/512, a
lerp rounded differently, a footprint clamped at a cube face's edge instead of crossing it.
"""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

from grader import oracle, robustness, sampling
from grader.oracle.models.common import only_texture
from grader.course import Course

LIGHT = "light: {position: [0.0, 0.0, 1.0, 0.0], Ia: [0.1, 0.1, 0.1], Id: [0.5, 0.5, 0.5], Is: [0.5, 0.5, 0.5]}"
MATERIAL = "material: {Ka: [0.1, 0.1, 0.1], Kd: [0.5, 0.5, 0.5], Ks: [0.5, 0.5, 0.5], shininess: 10"

PROBE_2D = f"""
assignment: probe_2d
title: texel probe
lighting_model: bump_mapping
interface:
  attributes: {{position: position, normal: normal, texcoord: texcoord, tangent: tangent}}
  uniforms:
    model_matrix: {{type: mat4, value: model_matrix}}
    view_matrix: {{type: mat4, value: view_matrix}}
    projection_matrix: {{type: mat4, value: projection_matrix}}
    normal_map: {{type: sampler2D, value: textures.normal_map}}
textures:
  normal_map: {{file: random.png, filter: linear, wrap: repeat}}
defaults:
  camera: {{eye: [0.4, 0.5, 2.6], target: [0, 0, 0], up: [0, 1, 0], fov_y: 45, near: 0.5, far: 20}}
  {LIGHT}
  {MATERIAL}}}
scenes:
  - name: magnified
    mesh: {{kind: box, size: 1.4}}
    model: {{rotate: [{{axis: [0, 1, 0], degrees: 30}}, {{axis: [1, 0, 0], degrees: 20}}]}}
  - name: minified_along_v
    mesh: {{kind: torus}}
    model: {{rotate: [{{axis: [1, 0, 0], degrees: 50}}]}}
    camera: {{eye: [0.0, 1.0, 5.0]}}
    textures: {{normal_map: {{file: random_big.png, filter: linear, wrap: repeat}}}}
"""
SOLUTION_2D = ("""#version 330 core
in vec3 position; in vec2 texcoord;
uniform mat4 model_matrix, view_matrix, projection_matrix;
out vec2 uv;
void main() { uv = texcoord; gl_Position = projection_matrix * view_matrix * model_matrix * vec4(position, 1.0); }
""", """#version 330 core
in vec2 uv; out vec4 fragColor;
uniform sampler2D normal_map;
void main() { fragColor = vec4(texture(normal_map, uv).rgb, 1.0); }
""")

PROBE_CUBE = f"""
assignment: probe_cube
title: cube map probe
lighting_model: environment_map
interface:
  attributes: {{position: position, normal: normal}}
  uniforms:
    model_matrix: {{type: mat4, value: model_matrix}}
    view_matrix: {{type: mat4, value: view_matrix}}
    projection_matrix: {{type: mat4, value: projection_matrix}}
    env_map: {{type: samplerCube, value: textures.env_map}}
textures:
  env_map: {{cube: {{px: px.png, nx: nx.png, py: py.png, ny: ny.png, pz: pz.png, nz: nz.png}}, filter: linear}}
defaults:
  camera: {{eye: [2.0, 1.6, 2.2], target: [0, 0, 0], up: [0, 1, 0], fov_y: 40, near: 0.5, far: 20}}
  {LIGHT}
  {MATERIAL}, reflectivity: 1.0}}
scenes:
  - name: sphere_of_normals
    mesh: {{kind: uv_sphere, stacks: 48, slices: 96}}
  - name: sphere_from_below
    mesh: {{kind: uv_sphere, stacks: 48, slices: 96}}
    camera: {{eye: [-1.0, -2.5, 1.5]}}
"""
SOLUTION_CUBE = ("""#version 330 core
in vec3 position; in vec3 normal;
uniform mat4 model_matrix, view_matrix, projection_matrix;
out vec3 wnorm;
void main() { wnorm = mat3(model_matrix) * normal;
              gl_Position = projection_matrix * view_matrix * model_matrix * vec4(position, 1.0); }
""", """#version 330 core
in vec3 wnorm; out vec4 fragColor;
uniform samplerCube env_map;
void main() { fragColor = vec4(texture(env_map, normalize(wnorm)).rgb, 1.0); }
""")


def _course(root, name, yaml_text, solution, images):
    (root / "assignments").mkdir(parents=True)
    (root / "assignments" / f"{name}.yaml").write_text(yaml_text)
    for file, pixels in images.items():
        Image.fromarray(pixels).save(root / "assignments" / file)
    folder = root / "reference" / "solutions" / name
    folder.mkdir(parents=True)
    (folder / "shader.vert").write_text(solution[0])
    (folder / "shader.frag").write_text(solution[1])
    return root


def _render(worker, root, name):
    result = worker.call(robustness.render_references, timeout=120, course=Course(root), assignment=name,
                         raw=True)
    assert result.status == "ok", result.detail
    return result.value.references, result.value.renderer


def _compare(scene, color, coverage, shader, monkeypatch):
    """Worst difference (in codes) and the interior pixel count, the oracle running ``shader``."""
    monkeypatch.setitem(oracle.SHADERS, scene.lighting_model, shader)
    frame = oracle.render(scene)
    eight = np.ones((3, 3), bool)
    interior = ndimage.binary_erosion(coverage, eight) & ndimage.binary_erosion(frame.coverage, eight) & ~frame.edges
    diff = np.abs(color.astype(np.float64) - frame.color).max(axis=2)[interior] * 255.0
    return diff, int(interior.sum())


def _llvmpipe(renderer: str):
    if "llvmpipe" not in renderer:
        pytest.skip(f"the fixed-point model is llvmpipe's filter (and D3D-class hardware's); this is {renderer}")


def test_2d_filtering_is_fixed_point_with_8_bit_weights(worker, tmp_path, monkeypatch):
    rng = np.random.default_rng(12)
    images = {"random.png": rng.integers(0, 256, (16, 16, 3), dtype=np.uint8),
              "random_big.png": rng.integers(0, 256, (128, 128, 3), dtype=np.uint8)}
    root = _course(tmp_path / "course", "probe_2d", PROBE_2D, SOLUTION_2D, images)
    references, renderer = _render(worker, root, "probe_2d")
    _llvmpipe(renderer)
    a = Course(root).load("probe_2d")

    def fixed(scene, f, pow_error):  # the normal-mapping model's lookup: level 0, undecided fragments labelled
        texture = only_texture(scene, "2d")
        return sampling.sample_2d(texture, f.uv)[:, :3], sampling.undecided(texture, f.uv).astype(np.int64)

    def exact(scene, f, pow_error):  # the specification's real-valued weights (sample_2d itself is fixed point now)
        return (sampling.sample_2d(only_texture(scene, "2d"), f.uv, exact=True)[:, :3],
                np.zeros(len(f.uv), np.int64))

    for scene in a.scenes:
        color, coverage = references[scene.name]
        diff, n = _compare(scene, color, coverage, fixed, monkeypatch)
        print(f"{scene.name}: {n} decided interior pixels, worst {diff.max():.4f} codes")
        assert n > 2000  # random texels: many fragments sit near a rounding boundary that matters
        assert diff.max() < 0.01, (scene.name, diff.max())  # the same code at every decided pixel
        # the exact-weight formula misses GL by up to a code and a half: the model is what agrees
        exact_diff, _ = _compare(scene, color, coverage, exact, monkeypatch)
        assert exact_diff.max() > 0.5 and (exact_diff > 0.1).mean() > 0.2, (scene.name, exact_diff.max())


def test_cube_maps_filter_across_face_edges(worker, tmp_path, monkeypatch):
    rng = np.random.default_rng(13)
    faces = {f"{face}.png": rng.integers(0, 256, (8, 8, 3), dtype=np.uint8)
             for face in ("px", "nx", "py", "ny", "pz", "nz")}
    root = _course(tmp_path / "course", "probe_cube", PROBE_CUBE, SOLUTION_CUBE, faces)
    references, _ = _render(worker, root, "probe_cube")
    a = Course(root).load("probe_cube")
    seen = {"seams": 0, "corners": 0}

    def seamless(scene, f, pow_error):
        # the world-space normal: the view's rotation undone (the model matrix is the identity)
        d = f.enorm @ np.asarray(scene.view_matrix, np.float64)[:3, :3]
        _, s, t = sampling.select_face(d)
        off = (np.c_[s, t] * 8 - 0.5 < 0) | (np.c_[s, t] * 8 - 0.5 > 7)
        seen["seams"] += int(off.any(axis=1).sum())
        seen["corners"] += int(off.all(axis=1).sum())
        return sampling.sample_cube(only_texture(scene, "cube"), d)[:, :3], np.zeros(len(d), np.int64)

    for scene in a.scenes:
        color, coverage = references[scene.name]
        diff, n = _compare(scene, color, coverage, seamless, monkeypatch)
        assert n > 10000
        # in float on every driver (the spec's formula), footprints that cross a face's edge included
        assert diff.max() < 0.05, (scene.name, diff.max())
    # random 8x8 faces: a quarter of the sphere samples across an edge, some across a corner
    assert seen["seams"] > 10000 and seen["corners"] > 300, seen
