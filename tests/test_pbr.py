"""The pbr assignment and its cook_torrance model: the oracle reads the YAML's tone map, the check can fail,
the stress bound, the handout, and calibrate's coverage has no HOLE the model cannot have (docs/accuracy.md,
"Physically based shading")."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from conftest import COURSE, run_cli
from grader import oracle
from grader.handout import render_handout
from grader.images import read_reference_png
from grader.lighting import MODELS
from grader.refstore import ReferenceStore

PBR = COURSE.load("pbr")


def _stored(scene):
    entry = ReferenceStore(COURSE.images_dir, COURSE.solutions_dir).stored_entry(scene)
    assert entry is not None, "run 'grader reference build --assignment pbr'"
    return read_reference_png(COURSE.images_dir / entry["file"])


def _material(scene, **fields):
    extra = tuple(sorted({**dict(scene.material.extra), **fields}.items()))
    return replace(scene, material=replace(scene.material, extra=extra))


@pytest.mark.parametrize("change", ["roughness", "metallic", "no tone map", "gamma 2.0"])
def test_the_oracle_check_fails_for_a_wrong_pbr_scene(change):
    """A roughness 10 % off, metallic 0.1 off, the tone map or the gamma not the YAML's: the check fails."""
    scene = PBR.scene("trefoil_three_lights")
    image, coverage = _stored(scene)
    assert oracle.agreement(image, coverage, oracle.render(scene)).passed()
    m = dict(scene.material.extra)
    options = dict(scene.lighting_options)
    wrong = {"roughness": lambda: _material(scene, roughness=m["roughness"] * 0.9),
             "metallic": lambda: _material(scene, metallic=m["metallic"] - 0.1),
             "no tone map": lambda: replace(scene, lighting_options=tuple(sorted({**options, "tone_map": "none"}.items()))),
             "gamma 2.0": lambda: replace(scene, lighting_options=tuple(sorted({**options, "gamma": 2.0}.items())))}[change]()
    ag = oracle.agreement(image, coverage, oracle.render(wrong))
    assert ag.interior_over > 100 and not ag.passed(), ag


def test_the_tone_map_and_gamma_are_the_yamls_and_bound_the_output():
    scene = PBR.scenes[0]
    assert dict(scene.lighting_options) == {"tone_map": "reinhard", "gamma": 2.2, "exposure": 1.0}
    model = MODELS["cook_torrance"]
    assert (model.brightest(scene) == 1.0).all()  # Reinhard maps into [0, 1), gamma keeps it there
    plain = replace(scene, lighting_options=(("exposure", 1.0), ("gamma", 1.0), ("tone_map", "none")))
    assert model.brightest(plain) is None  # a point light's 1/d² has no bound
    directional = replace(plain, lights=tuple(li for li in plain.lights if li.is_directional))
    bound = model.brightest(directional)
    assert bound is not None and (bound > 1.0).all()
    frame = oracle.render(directional)
    assert frame.color[frame.coverage].max() <= bound.max()
    text = render_handout(PBR)
    assert "out = c / (1 + c)   (Reinhard, per channel)" in text and "out^(1/2.2)" in text
    assert not model.scale_invariant and not model.bounded_by_terms


def test_calibrate_pbr_has_margins_and_no_hole_its_model_cannot_have(tmp_path):
    out = tmp_path / "cal.json"
    p = run_cli("calibrate", "--assignment", "pbr", "--json", out)
    assert p.returncode == 0, p.stdout + p.stderr
    (r,) = json.loads(out.read_text())["assignments"]
    assert r["ok"] and not r["uncaught"] and not r["correct_failures"] and not r["text_mismatches"]
    ff = r["margin"]["failing_fraction"]
    assert ff["worst_correct"] <= 0.5 * ff["threshold"] and ff["weakest_mistake"] >= 5 * ff["threshold"]
    assert "HOLE" not in p.stdout and r["coverage"]["holes"] == []
    by = {c["name"]: c for c in r["coverage"]["configurations"]}
    for name in ("light_behind", "clipped_sum"):  # Blinn-Phong's: the cook_torrance model cannot have them
        assert "cook_torrance" in by[name]["not_measured"] and not by[name]["hole"]
        assert f"{by[name]['label']:50} not measured: the cook_torrance lighting model does not define it" in p.stdout
    assert by["fresnel_rise"]["shown_by"] == ["glossy_floor_against_the_light"]
    assert by["non_uniform_scale"]["shown_by"] == ["scaled_torus_two_lights", "hidden_moved_lights"]
    assert "REDUNDANT" not in p.stdout  # every scene catches something
