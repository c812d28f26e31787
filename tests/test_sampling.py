"""The oracle's texture sampling (grader/sampling.py) against llvmpipe's, texel fetch by texel fetch.

A probe course renders, in float, a shader that outputs texture(tex, uv) (or texture(cube, n)) with
no lighting, on meshes whose texture coordinates come from GL's own interpolation; the oracle samples
the same textures at its own interpolated coordinates with its per-quad derivatives. Random-noise
textures are the hardest case (neighbouring texels differ by up to 255 codes) and the scenes minify
them by up to several mipmap levels. Figures: docs/accuracy.md, "Texture sampling".
"""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

from grader import oracle, robustness, sampling
from grader.oracle.models.common import normalize
from grader.course import Course
from grader.textures import Texture

VERT = """#version 330 core
in vec3 position;
in vec3 normal;
in vec2 texcoord;
uniform mat4 model_matrix, view_matrix, projection_matrix;
out vec2 uv;
out vec3 enorm;
void main()
{
    mat4 model_view = view_matrix * model_matrix;
    uv = texcoord;
    enorm = transpose(inverse(mat3(model_view))) * normal;
    gl_Position = projection_matrix * model_view * vec4(position, 1.0);
}
"""
FRAG_2D = """#version 330 core
in vec2 uv;
in vec3 enorm;
uniform sampler2D tex;
out vec4 color;
void main() { color = vec4(texture(tex, uv).rgb, 1.0); }
"""
FRAG_CUBE = """#version 330 core
in vec2 uv;
in vec3 enorm;
uniform samplerCube sky;
out vec4 color;
void main() { color = vec4(texture(sky, normalize(enorm)).rgb, 1.0); }
"""
LIGHT = "light: {position: [0, 0, 1, 0], Ia: [0, 0, 0], Id: [0, 0, 0], Is: [0, 0, 0]}"
MATERIAL = "material: {Ka: [0, 0, 0], Kd: [0, 0, 0], Ks: [0, 0, 0], shininess: 1}"
# scenes: name -> (mesh, model, camera): magnified, oblique (minified along one axis), far (several levels)
SCENES = {
    "sphere_near": ("{kind: uv_sphere, stacks: 24, slices: 48}", "{rotate: [{axis: [1, 0, 0], degrees: 20}]}",
                    "{eye: [0.0, 0.3, 2.6]}"),
    "box_oblique": ("{kind: box, size: 1.5}", "{rotate: [{axis: [0, 1, 0], degrees: 62}, {axis: [1, 0, 0], degrees: 30}]}",
                    "{eye: [0.2, 0.4, 3.2]}"),
    "torus_far": ("{kind: torus, major_radius: 1.0, minor_radius: 0.4}", "{rotate: [{axis: [1, 0, 0], degrees: 60}]}",
                  "{eye: [0.0, 1.0, 7.0]}"),
}
TEXTURES = {  # name -> YAML of the texture (random.png: 64² noise; random_npot.png: 48 × 40)
    "linear_mipmaps": "{file: random.png, mipmaps: true}",
    "linear_npot_clamp": "{file: random_npot.png, mipmaps: true, wrap: clamp}",
    "nearest_mipmaps": "{file: random.png, mipmaps: true, filter: nearest}",
    "linear_no_mipmaps": "{file: random.png}",
    "srgb_no_mipmaps": "{file: random.png, srgb: true}",
}


def _course(root, textures: dict, frag: str, sampler: str):
    rng = np.random.default_rng(5)
    (root / "assignments").mkdir(parents=True)
    Image.fromarray(rng.integers(0, 256, (64, 64, 3), dtype=np.uint8)).save(root / "assignments" / "random.png")
    Image.fromarray(rng.integers(0, 256, (40, 48, 3), dtype=np.uint8)).save(root / "assignments" / "random_npot.png")
    faces = rng.integers(0, 256, (6, 16, 16, 3), dtype=np.uint8)
    for name, face in zip(("px", "nx", "py", "ny", "pz", "nz"), faces):
        Image.fromarray(face).save(root / "assignments" / f"{name}.png")
    scenes = []
    for tname, tspec in textures.items():
        for sname, (mesh, model, camera) in SCENES.items():
            scenes.append(f"  - name: {tname}__{sname}\n    mesh: {mesh}\n    model: {model}\n    camera: {camera}\n"
                          f"    {LIGHT}\n    {MATERIAL}\n    textures: {{diffuse: {tspec}}}\n")
    value = "textures.diffuse"
    (root / "assignments" / "probe.yaml").write_text(
        "assignment: probe\ntitle: Sampling probe\nlighting_model: texture_mapping\n"
        "interface:\n  attributes: {position: position, normal: normal, texcoord: texcoord}\n  uniforms:\n"
        "    model_matrix: {type: mat4, value: model_matrix}\n    view_matrix: {type: mat4, value: view_matrix}\n"
        "    projection_matrix: {type: mat4, value: projection_matrix}\n"
        f"    {sampler}: {{type: {'samplerCube' if sampler == 'sky' else 'sampler2D'}, value: {value}}}\n"
        "defaults:\n  resolution: [128, 128]\n  camera: {target: [0, 0, 0], up: [0, 1, 0], fov_y: 40, near: 0.5, far: 30}\n"
        "scenes:\n" + "".join(scenes))
    solution = root / "reference" / "solutions" / "probe"
    solution.mkdir(parents=True)
    (solution / "shader.vert").write_text(VERT)
    (solution / "shader.frag").write_text(frag)
    return Course(root).load("probe")


def _gl_renders(worker, root) -> dict:
    result = worker.call(robustness.render_references, timeout=300, course=Course(root), assignment="probe",
                         raw=True)
    assert result.status == "ok", result.detail
    return result.value.references


def _differences(assignment, renders, monkeypatch, sample, sampling_mode="gpu") -> dict:
    """scene -> per-pixel worst channel difference (/255) over the interior (coverage eroded in both, and not
    next to a triangle of another UV chart: a pixel on a seam may belong to either side)."""
    def probe(scene, f, pow_error):
        return sample(scene, f), np.zeros(len(f.epos), np.int64)

    monkeypatch.setitem(oracle.SHADERS, "texture_mapping", probe)
    out = {}
    for scene in assignment.scenes:
        color, coverage = renders[scene.name]
        frame = oracle.render(scene, sampling=sampling_mode)
        inside = (ndimage.binary_erosion(coverage, np.ones((3, 3), bool)) & ndimage.binary_erosion(frame.coverage)
                  & ~frame.edges)
        out[scene.name] = np.abs(color.astype(np.float64) - frame.color).max(axis=2)[inside] * 255
    return out


@pytest.fixture(scope="module")
def probe_2d(worker, tmp_path_factory):
    root = tmp_path_factory.mktemp("sampling2d")
    assignment = _course(root, TEXTURES, FRAG_2D, "tex")
    return assignment, _gl_renders(worker, root)


def _diffuse(scene, f):
    return f.sample(dict(scene.textures)["diffuse"])[:, :3]


def test_8_bit_textures_sample_as_llvmpipe_does(probe_2d, monkeypatch):
    """Plain 8-bit textures: the fixed-point filter, per-quad LOD and generated mipmaps reproduce
    llvmpipe's fetches; what is left is the 1/256-texel rounding of a coordinate interpolated in
    float32 (GL) or float64 (oracle): at most one code, on a handful of pixels (with nearest
    filtering, a pixel on a texel boundary reads the neighbouring texel: a jump, on fewer still)."""
    assignment, renders = probe_2d
    diffs = _differences(assignment, renders, monkeypatch, _diffuse)
    for name, d in diffs.items():
        if name.startswith("srgb"):
            continue
        summary = f"{name}: worst {d.max():.3f}/255, {np.mean(d > 0.5) * 100:.3f} % over 0.5/255 of {d.size}"
        print(summary)
        assert d.size > 1000, summary
        if name.startswith("nearest"):  # a jump: a pixel on a texel (or level) boundary may read the neighbour
            assert np.mean(d > 0.5) < 0.001, summary
        else:
            assert d.max() <= 1.0 + 1e-3, summary
            assert np.mean(d > 0.5) < 0.003, summary


def test_srgb_textures_are_decoded_then_filtered(probe_2d, monkeypatch):
    """sRGB texels are decoded before filtering (§8.24); llvmpipe's decode is a polynomial within
    0.31/255 of the exact formula the oracle uses."""
    assignment, renders = probe_2d
    diffs = _differences(assignment, renders, monkeypatch, _diffuse)
    for name, d in diffs.items():
        if name.startswith("srgb"):
            print(f"{name}: worst {d.max():.3f}/255")
            assert 0.05 < d.max() < 0.5, name  # not exact (llvmpipe approximates), but far below a step


def test_the_specification_read_literally_is_further_from_llvmpipe(probe_2d, monkeypatch):
    """What the implementation choices are worth: with real-valued weights and per-pixel exact
    derivatives (sampling="spec") the minified scenes differ by several codes."""
    assignment, renders = probe_2d
    gpu = _differences(assignment, renders, monkeypatch, _diffuse)
    spec = _differences(assignment, renders, monkeypatch, _diffuse, sampling_mode="spec")
    name = "linear_mipmaps__torus_far"
    print(f"{name}: gpu worst {gpu[name].max():.2f}/255, spec worst {spec[name].max():.2f}/255")
    assert spec[name].max() > 4 * max(gpu[name].max(), 0.5)


def test_seamless_cube_map_filtering_matches(worker, tmp_path, monkeypatch):
    """A cube map read along the normal of a sphere (every face, edge and corner): the oracle's
    seamless float filter against llvmpipe's, linear and sRGB faces."""
    faces = "{cube: {px: px.png, nx: nx.png, py: py.png, ny: ny.png, pz: pz.png, nz: nz.png}}"
    textures = {"cube_linear": faces, "cube_srgb": faces[:-1] + ", srgb: true}"}
    assignment = _course(tmp_path, textures, FRAG_CUBE, "sky")
    renders = _gl_renders(worker, tmp_path)

    def sample(scene, f):
        return sampling.sample_cube(dict(scene.textures)["diffuse"], normalize(f.enorm))[:, :3]

    for name, d in _differences(assignment, renders, monkeypatch, sample).items():
        print(f"{name}: worst {d.max():.4f}/255 over {d.size} px")
        if name.startswith("cube_linear"):
            assert d.max() < 0.01, name  # float filtering on both sides: float32 rounding only
        else:
            assert d.max() < 0.35, name  # llvmpipe's sRGB decode polynomial


def test_generated_mipmaps_average_each_2x2_block():
    """A power-of-two level is the rounded average of 2×2 texels of the level above: the 8-bit
    lerps give (a + b + 1) >> 1 per axis, which the oracle builds for every level."""
    pixels = np.zeros((4, 4, 4), np.uint8)
    pixels[..., 3] = 255
    pixels[:2, :2, 0] = [[10, 11], [200, 201]]  # PNG rows: top first
    t = Texture("2d", pixels, mipmaps=True)
    level1 = sampling.levels(t).codes[1]  # GL order: row 0 is the PNG's bottom
    a, b = (10 + 11 + 1) >> 1, (200 + 201 + 1) >> 1
    assert level1[1, 0, 0] == (a + b + 1) >> 1
    assert level1[0, 1, 0] == 0 and len(sampling.levels(t).codes) == 3


def test_undecided_marks_only_coordinates_a_float32_rounding_can_move():
    """A coordinate half a 1/256 texel from a rounding boundary is decided; one on the boundary is undecided
    where the two roundings filter to different codes, and decided where the texels agree."""
    pixels = np.zeros((1, 4, 4), np.uint8)
    pixels[..., 3] = 255
    pixels[0, :, 0] = [0, 255, 255, 255]  # PNG row: texels 0 and 1 differ, 1..3 agree
    t = Texture("2d", pixels)
    # u·4·256 = 128 + 129.5: along texel 0 -> 1 on the boundary between weights 129 and 130 (codes 128 and 129)
    on_boundary, off_boundary, flat = (128 + 129.5) / 1024, (128 + 129.25) / 1024, (512 + 129.5) / 1024
    uv = np.array([[on_boundary, 0.5], [off_boundary, 0.5], [flat, 0.5]])
    assert sampling.undecided(t, uv).tolist() == [True, False, False]
    assert not sampling.undecided(Texture("2d", pixels, filter="nearest"), uv).any()


def test_a_degenerate_cube_direction_samples_nan_quietly():
    faces = np.full((6, 2, 2, 4), 200, np.uint8)
    t = Texture("cube", faces)
    with np.errstate(all="raise"):
        out = sampling.sample_cube(t, np.array([[0.0, 0.0, 0.0], [np.nan, 0.0, 1.0], [0.0, 0.0, 1.0]]))
    assert np.isnan(out[:2]).all() and np.allclose(out[2], 200 / 255)


def test_a_texture_with_replaced_pixels_is_sampled_from_its_own_texels():
    """The levels cache is keyed by the texels (Texture.digest), not the declaration (Texture.canonical, the
    scene's identity): the oracle tests' wrong maps (the same declaration, other pixels) must not read the
    original's levels."""
    from dataclasses import replace

    pixels = np.full((2, 2, 4), 255, np.uint8)
    original = Texture("2d", pixels, declared="sha256:same-file")
    changed = replace(original, pixels=255 - pixels)
    assert original.canonical() == changed.canonical() and original.digest != changed.digest
    uv = np.array([[0.5, 0.5]])
    assert sampling.sample_2d(original, uv)[0, 0] == 1.0 and sampling.sample_2d(changed, uv)[0, 0] == 0.0
