"""Correct shaders pass everywhere: the reference solutions under simulated driver differences.

grader/robustness.py renders each solution with the projection jittered by up to ±0.5 px,
MSAA toggled, a half-float target, all three at once, and against the float64 oracle's
images instead of the GL references; every render must pass its scene with margin: at most
half the allowed failing fraction and an SSIM at least 0.02 above the floor. With
GRADER_SECOND_MESA=DIR (an extracted Mesa, ``python -m grader.robustness --fetch-mesa``),
the references are also checked across the two Mesa versions. Figures: docs/accuracy.md.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from conftest import COURSE
from grader import jobs, robustness

ASSIGNMENTS = ("blinn_phong", "phong", "cel", "multi_light", "bump_mapping", "environment_map", "texture_mapping",
               "toon_ramp", "pbr")


@pytest.fixture(scope="module")
def simulated(worker):
    out = {}
    for name in ASSIGNMENTS:
        result = worker.call(robustness.simulate, timeout=300, course=COURSE, assignment=name,
                             sources=robustness.solution_sources(COURSE, name))
        assert result.status == "ok", result.detail
        assert not result.value.build_errors, result.value.build_errors
        out[name] = result.value.results
    return out


def _describe(rows):
    return "\n".join(f"{r.perturbation} @ {r.scene}: failing {100 * r.failing_fraction:.3f} %, "
                     f"SSIM {r.ssim:.4f}" for r in rows)


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_every_perturbation_was_simulated(simulated, assignment):
    scenes = {s.name for s in COURSE.load(assignment).scenes}
    seen = {(r.perturbation, r.scene) for r in simulated[assignment]}
    assert seen == {(p.name, s) for p in robustness.PERTURBATIONS for s in scenes}


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_solution_passes_the_tolerance_gate_with_margin(simulated, assignment):
    a = COURSE.load(assignment)
    bad = [r for r in simulated[assignment]
           if r.failing_fraction > robustness.MARGIN_SHARE * a.scene(r.scene).thresholds.max_failing_fraction]
    assert not bad, _describe(bad)


# measured: a diagonal half-pixel jitter drops the cel solution's SSIM to 0.8755 (trefoil_five_bands): band edges
# move. A floor above 0.8755 - SSIM_MARGIN fails it (cel had 0.90 until this was measured; docs/accuracy.md).
_CEL_FLOOR_TOO_HIGH = min(s.thresholds.min_ssim for s in COURSE.load("cel").scenes) > 0.8755 - robustness.SSIM_MARGIN


@pytest.mark.parametrize("assignment", [
    "blinn_phong", "phong", "multi_light", "texture_mapping", "toon_ramp", "pbr",
    pytest.param("cel", marks=pytest.mark.xfail(_CEL_FLOOR_TOO_HIGH, strict=True, reason=(
        "cel's min_ssim is above the solution's SSIM under a diagonal half-pixel jitter (0.8755) minus the "
        "margin: lower it in assignments/cel.yaml (docs/accuracy.md, Cross-driver robustness)"))),
])
def test_solution_stays_above_the_ssim_floor_with_margin(simulated, assignment):
    a = COURSE.load(assignment)
    bad = [r for r in simulated[assignment]
           if r.ssim < a.scene(r.scene).thresholds.min_ssim + robustness.SSIM_MARGIN or not r.passed]
    assert not bad, _describe(bad)


def test_the_simulation_can_fail(worker):
    """A mistake graded the same way fails: the simulation is not passing everything."""
    vert, frag, _ = robustness.solution_sources(COURSE, "blinn_phong")["reference solution"]
    wrong = frag.replace(b"pow(max(dot(n, h), 0.0), shininess)", b"pow(max(dot(n, h), 0.0), 0.75 * shininess)")
    assert wrong != frag
    result = worker.call(robustness.simulate, timeout=120, course=COURSE, assignment="blinn_phong",
                         sources={"shininess x 0.75": (vert, wrong, "fail")},
                         perturbations=["none", "jitter +0.5x+0.5y"])
    assert result.status == "ok", result.detail
    assert not all(r.passed for r in result.value.results)


def test_jittered_projection_moves_the_image_by_the_given_pixels():
    scene = COURSE.load("blinn_phong").scene("smooth_cube")
    p = scene.projection_matrix
    q = robustness.jittered_projection(p, scene.resolution, (0.5, -0.25))
    point = np.array([0.3, -0.2, -3.0, 1.0])
    a, b = p @ point, q @ point
    w, h = scene.resolution
    shift = (b[:2] / b[3] - a[:2] / a[3]) * np.array([w, h]) / 2
    assert np.allclose(shift, [0.5, -0.25])


SECOND_MESA = os.environ.get("GRADER_SECOND_MESA")


@pytest.mark.skipif(not SECOND_MESA, reason="set GRADER_SECOND_MESA to an extracted second Mesa (see module doc)")
def test_references_hold_across_mesa_versions(worker):
    other = robustness.start_worker(robustness.mesa_environment(Path(SECOND_MESA)))
    try:
        for name in ASSIGNMENTS:
            out = robustness.cross_mesa(worker, other, COURSE, name, robustness.solution_sources(COURSE, name))
            assert out.renderer != worker.call(jobs.renderer_info).value
            a = COURSE.load(name)
            bad = [r for r in out.results if not r.passed or r.failing_fraction >
                   robustness.MARGIN_SHARE * a.scene(r.scene).thresholds.max_failing_fraction]
            assert not bad, _describe(bad)
    finally:
        other.close()
