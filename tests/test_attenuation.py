"""The attenuation assignment: distance attenuation and spotlights (assignments/attenuation.yaml).

What the shared tests do not already say about it: the lighting model's brightness bound
(what ``grader stress`` holds a render to), that the oracle check sees a wrong attenuation, cone
or exponent, that its stored mistake renders are current, that the solution passes with margin
under simulated driver differences (its cones have hard edges), and that stress finds what the
bound and the probe are there for. (tests/test_corpus.py checks the corpus's verdicts and hints.)
Figures: docs/accuracy.md.
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from conftest import COURSE, ROOT, SOLUTIONS
from grader import oracle, robustness
from grader.corpus import load_corpus
from grader.images import read_reference_png
from grader.lighting import model
from grader.refstore import ReferenceStore
from grader.stress.command import stress_folder

NAME = "attenuation"
CORPUS = ROOT / "tests" / "corpus"


def _with_light_field(scene, k, field, value):
    li = scene.lights[k]
    extra = tuple((f, value if f == field else v) for f, v in li.extra)
    assert any(f == field for f, _ in li.extra)
    lights = list(scene.lights)
    lights[k] = replace(li, extra=extra)
    return replace(scene, lights=tuple(lights))


def test_brightest_is_the_terms_for_kc_at_least_one_and_scales_with_one_over_kc():
    scene = COURSE.load(NAME).scene("two_point_lights_ambient")
    m, lights = scene.material, scene.lights
    terms = sum((np.multiply(m.Ka, li.Ia) + np.multiply(m.Kd, li.Id) + np.multiply(m.Ks, li.Is))[:3] for li in lights)
    bound = model(NAME).brightest(scene)
    # light 1 has kc = 1.5: its direct terms can reach only 1/1.5 of themselves
    li = lights[1]
    direct1 = (np.multiply(m.Kd, li.Id) + np.multiply(m.Ks, li.Is))[:3]
    assert np.allclose(bound, terms - direct1 + direct1 / 1.5)
    half = model(NAME).brightest(_with_light_field(scene, 0, "attenuation", (0.5, 0.5, 0.25)))
    li = lights[0]
    direct0 = (np.multiply(m.Kd, li.Id) + np.multiply(m.Ks, li.Is))[:3]
    assert np.allclose(half, bound + direct0)  # 1/kc = 2: the direct terms once more
    assert model(NAME).brightest(_with_light_field(scene, 0, "attenuation", (0.0, 0.5, 0.25))) is None
    assert not model(NAME).scale_invariant


def _stored_reference(scene):
    entry = ReferenceStore(COURSE.images_dir, COURSE.solutions_dir).stored_entry(scene)
    assert entry is not None, f"{scene.name}: stale reference; run 'grader reference build --assignment {NAME}'"
    return read_reference_png(COURSE.images_dir / entry["file"])


@pytest.mark.parametrize("change", ["kq", "cutoff", "exponent", "spot_direction"])
def test_the_oracle_check_fails_for_a_wrong_attenuation_or_cone(change):
    scene = COURSE.load(NAME).scene("spotlight_floor")
    image, coverage = _stored_reference(scene)
    assert oracle.agreement(image, coverage, oracle.render(scene)).passed()
    fields = scene.lights[0].fields()
    if change == "kq":
        kc, kl, kq = fields["attenuation"]
        wrong = _with_light_field(scene, 0, "attenuation", (kc, kl, kq * 0.9))
    elif change == "cutoff":  # one degree wider
        wrong = _with_light_field(scene, 0, "spot_cutoff", fields["spot_cutoff"] + 1.0)
    elif change == "exponent":
        wrong = _with_light_field(scene, 0, "spot_exponent", fields["spot_exponent"] + 1.0)
    else:  # the cone's axis tilted by about 2 degrees
        x, y, z = fields["spot_direction"]
        wrong = _with_light_field(scene, 0, "spot_direction", (x + 0.07, y, z))
    ag = oracle.agreement(image, coverage, oracle.render(wrong))
    assert ag.interior_over > 100 and not ag.passed(), ag


def test_the_oracle_refuses_a_directional_light():
    scene = COURSE.load(NAME).scene("point_light_falloff")
    li = scene.lights[0]
    bad = replace(scene, lights=(replace(li, position=(*li.position[:3], 0.0)),))
    with pytest.raises(ValueError, match="point lights and spotlights"):
        oracle.render(bad)


def test_store_is_current():
    """Every stored mistake render belongs to the scene as it is now (else: grader calibrate --write-mistakes)."""
    a = COURSE.load(NAME)
    entries = json.loads((COURSE.mistakes_dir / "manifest.json").read_text())["assignments"][NAME]
    hashes = {s.name: s.render_hash for s in a.scenes}
    with_hint = {c.name for c in load_corpus(NAME, CORPUS) if c.hint}
    # and the starter template's renders (its hint: the corpus's template.yaml, grader/diagnosis.py)
    assert set(entries) == with_hint | {"template"} and entries["template"]["kind"] == "template"
    for case, entry in entries.items():
        for name, where in entry["scenes"].items():
            assert hashes.get(name) == where["scene_hash"], f"{case}/{name} is stale"
            assert (COURSE.mistakes_dir / where["file"]).is_file()


def test_solution_passes_every_perturbation_with_margin(worker):
    """The hard cone edges move with the raster: the solution keeps half the failing allowance and SSIM 0.02
    above the floor under jitter, MSAA, fp16 and oracle references (measured worst: docs/accuracy.md)."""
    result = worker.call(robustness.simulate, timeout=300, course=COURSE, assignment=NAME,
                         sources=robustness.solution_sources(COURSE, NAME))
    assert result.status == "ok", result.detail
    assert not result.value.build_errors, result.value.build_errors
    rows = result.value.results
    a = COURSE.load(NAME)
    assert {(r.perturbation, r.scene) for r in rows} == {(p.name, s.name) for p in robustness.PERTURBATIONS
                                                              for s in a.scenes}
    bad = [r for r in rows if not r.passed
           or r.failing_fraction > robustness.MARGIN_SHARE * a.scene(r.scene).thresholds.max_failing_fraction
           or r.ssim < a.scene(r.scene).thresholds.min_ssim + robustness.SSIM_MARGIN]
    assert not bad, [(r.perturbation, r.scene, r.failing_fraction, r.ssim) for r in bad]


def _mutant(tmp_path, name, old, new):
    frag = (SOLUTIONS / NAME / "shader.frag").read_text()
    assert old in frag
    folder = tmp_path / name
    folder.mkdir()
    (folder / "shader.vert").write_text((SOLUTIONS / NAME / "shader.vert").read_text())
    (folder / "shader.frag").write_text(frag.replace(old, new))
    return folder


def test_stress_holds_a_render_to_the_attenuated_bound(worker, tmp_path):
    # multiplying by kc + kl·d + kq·d² instead of dividing: brighter than any correct render can be
    folder = _mutant(tmp_path, "multiplied", "float att = 1.0 / (", "float att = (")
    doc = stress_folder(folder, NAME, COURSE, worker=worker)
    high = [f for f in doc["findings"] if f["kind"] == "out_of_range" and "above" in f["message"]]
    assert high, doc["findings"][:5]
    assert not any(f["kind"] == "scale_dependence" for f in doc["findings"])  # not asked of this model


def test_stress_flags_a_point_light_run_through_the_cone(worker, tmp_path):
    # spot_cutoff 180 not special-cased: pow() of the negative cosines behind the light's spot direction
    folder = _mutant(tmp_path, "cone", "    if (spot_cutoff[i] == 180.0)\n        return 1.0;\n", "")
    doc = stress_folder(folder, NAME, COURSE, worker=worker)
    ub = [f for f in doc["findings"] if f["kind"] == "undefined_behaviour" and f["operation"] == "pow"]
    assert ub and any("x < 0" in f["message"] for f in ub), doc["findings"][:5]


def test_handout_calls_each_light_what_it_is():
    """A light with spot_cutoff 180 is listed as a point light, any other as a spotlight (grader.lighting)."""
    from grader.handout import render_handout

    a = COURSE.load(NAME)
    text = render_handout(a)
    for s in a.scenes:
        if s.hidden:
            continue
        section = text.split(f"### {s.name} ", 1)[1].split("### ", 1)[0]
        for k, li in enumerate(s.lights):
            kind = "point" if li.fields()["spot_cutoff"] == 180.0 else "spotlight"
            assert f"- light[{k}] ({kind}): " in section, (s.name, k)
    assert (ROOT / "assignments" / f"{NAME}.md").read_text() == text
