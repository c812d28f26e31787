"""The stored GL reference images agree with the independent float64 oracle (grader/oracle/).

Covered interior pixels must be within 2/255 (8-bit rounding alone is 0.5/255); pixels at
silhouettes, occlusion contours and cel band edges are judged shift-tolerantly (radius 1,
2/255). A wrong reference solution, a wrong scene upload or a driver bug fails here before
it fails a whole class. Figures: docs/accuracy.md, "Reference oracle".
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from conftest import COURSE
from grader import oracle, robustness
from grader.images import read_reference_png
from grader.refstore import ReferenceStore

# every render: a still scene, or each frame of an animated one (label "name@k", docs/assignments.md)
SCENES = [(name, render.label) for name in COURSE.names() for scene in COURSE.load(name).scenes
          for render in scene.renders]
_FIGURES: dict = {}


def _render(assignment, label):
    """The scene drawn under ``label``: a still scene, or frame k of an animated one ("name@k")."""
    name = label.split("@", 1)[0]
    return next(r for r in COURSE.load(assignment).scene(name).renders if r.label == label)


def _stored_reference(scene):
    entry = ReferenceStore(COURSE.images_dir, COURSE.solutions_dir).stored_entry(scene)
    assert entry is not None, (f"{scene.assignment}/{scene.name}: the stored reference is stale (the YAML or the "
                               f"solution changed); run 'grader reference build'")
    return read_reference_png(COURSE.images_dir / entry["file"])


@pytest.mark.parametrize("assignment,scene_name", SCENES, ids=[f"{a}/{s}" for a, s in SCENES])
def test_reference_image_agrees_with_the_oracle(assignment, scene_name, record_property):
    scene = _render(assignment, scene_name)
    image, coverage = _stored_reference(scene)
    frame = oracle.render(scene)
    ag = oracle.agreement(image, coverage, frame)
    _FIGURES[f"{assignment}/{scene_name}"] = ag
    record_property("interior_max_diff_255", ag.interior_max_diff)
    record_property("edge_failing", ag.edge_failing)
    summary = (f"{assignment}/{scene_name}: interior {ag.interior_pixels} px, worst {ag.interior_max_diff:.2f}/255, "
               f"{ag.interior_over} over 2/255; edge {ag.edge_pixels} px, {ag.edge_failing} failing; "
               f"coverage differs at {ag.coverage_mismatch} px")
    print(summary)
    # the check means something only if most of the object is judged strictly
    assert ag.interior_pixels > 2 * ag.edge_pixels, summary
    assert ag.interior_over == 0, summary
    assert ag.edge_failing == 0, summary
    assert ag.coverage_mismatch <= 0.002 * coverage.sum(), summary


def test_worst_figures_over_all_scenes():
    """Printed (pytest -s) so the figures in docs/accuracy.md can be re-measured in one run."""
    if len(_FIGURES) < len(SCENES):
        pytest.skip("run with the per-scene tests")
    worst = max(_FIGURES.items(), key=lambda kv: kv[1].interior_max_diff)
    most_cov = max(_FIGURES.items(), key=lambda kv: kv[1].coverage_mismatch)
    print(f"oracle vs GL over {len(_FIGURES)} scenes: worst interior difference {worst[1].interior_max_diff:.2f}/255 "
          f"({worst[0]}), edge pixels failing {sum(a.edge_failing for a in _FIGURES.values())}, "
          f"most coverage differences {most_cov[1].coverage_mismatch} px ({most_cov[0]})")
    assert worst[1].interior_max_diff <= oracle.INTERIOR_TOLERANCE


@pytest.mark.parametrize("change", ["shininess", "Kd", "light"])
def test_the_oracle_check_fails_for_a_wrong_scene(change):
    """A wrong material or light in what the reference shows must not pass unnoticed."""
    scene = COURSE.load("blinn_phong").scene("rotated_camera")
    image, coverage = _stored_reference(scene)
    m = scene.material
    if change == "shininess":  # 25 % off: SSIM alone scores this 0.992 (NOTES.md)
        wrong = replace(scene, material=replace(m, shininess=m.shininess * 0.75))
    elif change == "Kd":
        wrong = replace(scene, material=replace(m, Kd=tuple(np.array(m.Kd) * [1.0, 0.97, 1.0, 1.0])))
    else:  # the light left in world space is the same as this light moved
        li = scene.lights[0]
        wrong = replace(scene, lights=(replace(li, position=(*np.array(li.position[:3]) + [0.1, 0, 0], 1.0)),))
    ag = oracle.agreement(image, coverage, oracle.render(wrong))
    assert ag.interior_over > 100, ag
    assert not ag.passed()


def test_the_oracle_check_fails_for_a_shifted_raster():
    """One whole pixel of raster shift is not a sub-pixel driver difference: the edges fail."""
    scene = COURSE.load("blinn_phong").scene("smooth_cube")
    image, coverage = _stored_reference(scene)
    p = scene.projection_matrix.copy()
    p[0, 2] -= 2 * 2.0 / scene.resolution[0]  # two pixels to the right, in NDC
    ag = oracle.agreement(image, coverage, oracle.render(scene, projection_matrix=p))
    assert ag.edge_failing > 50 and not ag.passed(), ag


def test_every_lighting_model_is_one_module_registered_once():
    """grader/oracle/models/<model>.py per lighting model the grader knows by name, each its own shade():
    the registry is built once from the modules, and the rasteriser knows no lighting model."""
    import ast
    from pathlib import Path

    from grader.lighting import MODELS

    folder = Path(oracle.__file__).parent
    modules = {p.stem for p in (folder / "models").glob("*.py")} - {"__init__", "common"}
    assert modules == set(oracle.SHADERS) == set(MODELS)
    for name, shade in oracle.SHADERS.items():
        assert shade.__module__ in (f"grader.oracle.models.{name}", "grader.oracle.models.blinn_phong"), name
    registry = ast.parse((folder / "models" / "__init__.py").read_text())
    assigned = [t.id for n in ast.walk(registry) if isinstance(n, (ast.Assign, ast.AnnAssign))
                for t in (n.targets if isinstance(n, ast.Assign) else [n.target]) if isinstance(t, ast.Name)]
    assert assigned.count("SHADERS") == 1 and assigned.count("SHADED") == 1
    raster = ast.parse((folder / "raster.py").read_text())
    imported = {n.module for n in ast.walk(raster) if isinstance(n, ast.ImportFrom)}
    assert not any(m and "models" in m for m in imported), imported


def test_rasterizer_conventions_on_a_known_triangle():
    """Pixel centres at +0.5, shared edges drawn once, depth test keeps the nearer triangle."""
    # two triangles sharing the diagonal of a 4x4 square exactly covering pixels 0..3
    w = 1.0
    quad = np.array([[[-1, -1, 0, w], [1, -1, 0, w], [1, 1, 0, w]],
                     [[-1, -1, 0, w], [1, 1, 0, w], [-1, 1, 0, w]]], float)
    winner, bary, depth = oracle.rasterize(quad, 4, 4)
    assert (winner >= 0).all()  # every pixel centre is inside exactly one of them
    counts = np.bincount(winner.ravel(), minlength=2)
    assert counts.sum() == 16 and counts.min() >= 4
    assert np.allclose(bary.sum(axis=2), 1.0)
    # a nearer triangle drawn later wins, a farther one drawn later loses
    near = quad[:1].copy()
    near[..., 2] = -0.5
    far = quad[:1].copy()
    far[..., 2] = 0.5
    winner, _, depth = oracle.rasterize(np.concatenate([quad[:1], near, far]), 4, 4)
    assert set(np.unique(winner)) <= {-1, 1}
    assert np.isclose(depth[winner == 1], 0.25).all()


def test_spec_pow_brackets_the_exact_value_by_glsl_precision():
    """pow() at GLSL 4.60's precision limit: exp2(y·log2 x), log2 within 2^-21 on [0.5, 2]."""
    x = np.linspace(0.5, 1.0, 11)
    exact = oracle.spec_pow(x, 64.0)
    hi, lo = oracle.spec_pow(x, 64.0, +1), oracle.spec_pow(x, 64.0, -1)
    assert (lo < exact).all() and (exact < hi).all()
    # 64 · 2^-21 in the exponent (2.1e-5 relative) plus exp2's (3 + 2|t|) ULP: far below one 8-bit step
    rel = hi / exact - 1
    t = 64 * np.abs(np.log2(x))
    assert np.allclose(rel, (1 + 64 * 2.0 ** -21 * np.log(2)) * (1 + (3 + 2 * t) * 2.0 ** -23) - 1, rtol=0.01)
    assert rel.max() < 4e-5
    assert oracle.spec_pow(np.array([0.0]), 8.0, 1)[0] == 0.0


FLOAT_TOLERANCE = 0.05  # /255; measured worst 0.0095/255 (phong/scaled_torus), float32 against float64
# A textured scene's texel fetch is 8-bit on llvmpipe: the oracle reproduces it (grader/sampling.py), but a
# coordinate interpolated in float32 or float64 may round to the neighbouring 1/256 of a texel (one code
# where neighbouring texels differ a lot), and sRGB texels are decoded by a polynomial (0.30/255).
# Measured worst 0.79/255 (texture_mapping/checker_coarse_sphere, docs/accuracy.md).
FLOAT_TOLERANCE_TEXTURED = 1.0


def test_float_renders_agree_with_the_oracle_far_below_one_8_bit_step(worker):
    """Before quantisation: a fresh float32 GL render of each solution against the float64 oracle.

    The 8-bit check above cannot see an error under half a step; this one sees 1/5000 of a step.
    """
    from scipy import ndimage

    worst = (0.0, "")
    worst_textured = (0.0, "")
    for name in COURSE.names():
        result = worker.call(robustness.render_references, timeout=120, course=COURSE, assignment=name, raw=True)
        assert result.status == "ok", result.detail
        for scene in (r for s in COURSE.load(name).scenes for r in s.renders):
            color, coverage = result.value.references[scene.label]
            frame = oracle.render(scene)
            eight = np.ones((3, 3), bool)
            interior = (ndimage.binary_erosion(coverage, eight) & ndimage.binary_erosion(frame.coverage, eight)
                        & ~frame.edges)
            diff = np.abs(color.astype(np.float64) - frame.color).max(axis=2)[interior].max() * 255
            if scene.textures:
                worst_textured = max(worst_textured, (diff, f"{name}/{scene.label}"))
            else:
                worst = max(worst, (diff, f"{name}/{scene.label}"))
    print(f"float GL vs oracle, interior: worst {worst[0]:.4f}/255 ({worst[1]}); textured scenes "
          f"{worst_textured[0]:.4f}/255 ({worst_textured[1]})")
    assert worst[0] < FLOAT_TOLERANCE, worst
    assert worst_textured[0] < FLOAT_TOLERANCE_TEXTURED, worst_textured



def _with_texture(scene, change):
    """The scene with its one texture changed: the normal map's green flipped (the DirectX convention,
    which mirrors every bump along v) or a cube map's +x and -x faces swapped."""
    (name, t), = scene.textures
    pixels = t.pixels.copy()
    if change == "green_flipped":
        pixels[..., 1] = 255 - pixels[..., 1]
    else:
        pixels[[0, 1]] = pixels[[1, 0]]
    return replace(scene, textures=((name, replace(t, pixels=pixels)),))


@pytest.mark.parametrize("assignment,scene_name,change", [
    ("bump_mapping", "rotated_camera_domes", "green_flipped"),
    ("bump_mapping", "torus_mirrored_bitangent", "green_flipped"),
    ("environment_map", "rotated_camera_mirror", "faces_swapped"),
    ("environment_map", "rotated_camera_mirror", "reflectivity"),
])
def test_the_oracle_check_fails_for_a_wrong_map(assignment, scene_name, change):
    """A normal map read the wrong way, a cube map with its faces mixed up or another mix must show."""
    scene = COURSE.load(assignment).scene(scene_name)
    image, coverage = _stored_reference(scene)
    if change == "reflectivity":  # 0.65 -> 0.6
        m = scene.material
        wrong = replace(scene, material=replace(m, extra=tuple((k, 0.6 if k == "reflectivity" else v)
                                                               for k, v in m.extra)))
    else:
        wrong = _with_texture(scene, change)
    ag = oracle.agreement(image, coverage, oracle.render(wrong))
    assert ag.interior_over > 1000, ag
    assert not ag.passed()


@pytest.mark.parametrize("frame", [2, 5])
def test_the_oracle_check_fails_for_a_frame_drawn_with_another_frames_light(frame):
    """Each frame of an animated scene is checked against its own light: frame k's reference drawn with
    frame 0's light (a reference built from a frozen light) fails."""
    scene = COURSE.load("moving_light").scene("orbit_rotated_camera")
    render = scene.renders[frame]
    image, coverage = _stored_reference(render)
    assert render.lights[0].position != scene.renders[0].lights[0].position
    ag = oracle.agreement(image, coverage, oracle.render(replace(render, lights=scene.renders[0].lights)))
    assert ag.interior_over > 1000, ag
    assert not ag.passed()
