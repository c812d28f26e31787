"""The diagnosis hint: named only when one known mistake clearly matches the render."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from conftest import COURSE, ROOT, solution
from grader import compare as cmp
from grader.diagnosis import MistakeStore, choose, gate_fraction, prepare, prepared_fraction
from grader.images import read_reference_png

PHONG_HINT = "Phong's r·v lobe instead of Blinn-Phong's n·h"


def hints(doc):
    return [s["message"].split("Hint: ", 1)[1] for s in doc["assignments"][0]["scenes"] if "Hint: " in s["message"]]


def test_rule_names_only_a_clear_winner():
    limit = 0.01
    assert choose({"a": 0.0, "b": 0.30}, 0.40, limit) == ("a", 0.30)
    assert choose({"a": 0.0, "b": 0.015}, 0.40, limit) is None  # b looks almost as alike
    assert choose({"a": 0.0, "b": 0.30}, 0.015, limit) is None  # so does the reference
    assert choose({"a": 0.05, "b": 0.16}, 0.40, limit) is None  # 3 * 0.06 > 0.17
    assert choose({"a": 0.05, "b": 0.17}, 0.40, limit) == ("a", 0.17)
    assert choose({}, 0.5, limit) is None


def test_phong_lobe_written_differently_gets_the_phong_hint(grade_folder, write_submission):
    # not the corpus file: world space, the reflection written out, other names
    vert = (ROOT / "tests/corpus/blinn_phong/ok_world_space/shader.vert").read_text()
    frag = """#version 330 core
in vec3 wpos;
in vec3 wnorm;
out vec4 fragColor;
uniform mat4 view_matrix;
uniform vec4 light_position, Ia, Id, Is;
uniform vec4 Ka, Kd, Ks;
uniform float shininess;
void main()
{
    vec3 N = normalize(wnorm);
    vec3 E = normalize(inverse(view_matrix)[3].xyz - wpos);
    vec3 L = normalize(light_position.xyz - light_position.w * wpos);
    vec3 R = 2.0 * dot(N, L) * N - L;
    float spec = pow(max(dot(R, E), 0.0), shininess);
    fragColor = vec4((Ka * Ia + Kd * Id * max(dot(N, L), 0.0) + Ks * Is * spec).rgb, 1.0);
}
"""
    doc = grade_folder(write_submission({"blinn_phong": (vert, frag)}), "blinn_phong")
    found = hints(doc)
    assert len(found) >= 4, [s["message"] for s in doc["assignments"][0]["scenes"]]
    assert all(PHONG_HINT in h for h in found), found


def test_correct_and_unrelated_renders_get_no_hint(grade_folder, write_submission):
    vert, frag = solution("blinn_phong")
    flat = frag.replace("fragColor = vec4((ambient + diffuse + specular).rgb, 1.0);",
                        "fragColor = vec4(0.5 * n + 0.5, 1.0); // normals as colours")
    assert flat != frag
    root = write_submission({"blinn_phong": (vert, frag)})
    doc = grade_folder(root, "blinn_phong")
    assert doc["assignments"][0]["passed"] and not hints(doc)
    root = write_submission({"blinn_phong": (vert, flat)}, root.parent / "other")
    doc = grade_folder(root, "blinn_phong")
    assert not doc["assignments"][0]["passed"] and not hints(doc)


def test_reference_image_matches_no_mistake():
    a = COURSE.load("blinn_phong")
    store = MistakeStore(COURSE.mistakes_dir)
    for scene in a.scenes:
        assert store.candidates(scene), f"no stored mistakes for {scene.name}: run grader calibrate --write-mistakes"
        image, coverage = read_reference_png(ROOT / "reference/images/blinn_phong" / f"{scene.name}.png")
        assert store.match(scene, image, coverage, 0.0) is None


def test_stale_and_missing_stores_give_no_hint(tmp_path):
    a = COURSE.load("blinn_phong")
    scene = a.scenes[0]
    assert MistakeStore(tmp_path / "nothing").candidates(scene) == []
    root = tmp_path / "mistakes"
    shutil.copytree(COURSE.mistakes_dir / "blinn_phong", root / "blinn_phong")
    manifest = json.loads((COURSE.mistakes_dir / "manifest.json").read_text())
    for entry in manifest["assignments"]["blinn_phong"].values():
        for where in entry["scenes"].values():
            where["scene_hash"] = "0" * 64  # as if the scene changed after the store was built
    (root / "manifest.json").write_text(json.dumps(manifest))
    assert MistakeStore(root).candidates(scene) == []
    (root / "manifest.json").write_text("{ not json")
    assert MistakeStore(root).candidates(scene) == []


@pytest.mark.parametrize("assignment", ["blinn_phong", "phong", "cel", "multi_light", "bump_mapping",
                                        "environment_map", "moving_light"])
def test_store_is_current(assignment):
    """Every stored mistake render belongs to the scene as it is now (else: grader calibrate --write-mistakes)."""
    a = COURSE.load(assignment)
    manifest = json.loads((COURSE.mistakes_dir / "manifest.json").read_text())
    entries = manifest["assignments"][assignment]
    hashes = {r.label: r.render_hash for s in a.scenes for r in s.renders}  # name@k for each frame
    for case, entry in entries.items():
        for name, where in entry["scenes"].items():
            assert hashes.get(name) == where["scene_hash"], f"{case}/{name} is stale"
            assert (COURSE.mistakes_dir / where["file"]).is_file()
    assert np.mean([len(e["scenes"]) for e in entries.values()]) >= 3


def test_reference_build_notes_a_stale_store(tmp_path, capsys):
    from grader.reference.command import _note_stale_mistakes

    a = COURSE.load("cel")
    _note_stale_mistakes([a], COURSE.mistakes_dir)
    assert "stale" not in capsys.readouterr().out
    manifest = json.loads((COURSE.mistakes_dir / "manifest.json").read_text())
    entry = next(e for e in manifest["assignments"]["cel"].values() if a.scenes[0].name in e["scenes"])
    entry["scenes"][a.scenes[0].name]["scene_hash"] = "0" * 64
    (tmp_path / "manifest.json").write_text(json.dumps(manifest))
    _note_stale_mistakes([a], root=tmp_path)
    out = capsys.readouterr().out
    assert a.scenes[0].name in out and "grader calibrate --assignment cel --write-mistakes" in out


def test_fast_gate_equals_the_scoring_gate():
    """The diagnosis's prepared gate gives compare()'s failing fraction exactly."""
    a = COURSE.load("multi_light")
    manifest = json.loads((COURSE.mistakes_dir / "manifest.json").read_text())["assignments"]["multi_light"]
    for scene in a.scenes[:3]:
        ref, ref_cov = read_reference_png(ROOT / "reference/images/multi_light" / f"{scene.name}.png")
        files = [e["scenes"][scene.name]["file"] for e in manifest.values() if scene.name in e["scenes"]][:4]
        renders = [(ref, ref_cov)] + [read_reference_png(COURSE.mistakes_dir / f) for f in files]
        checked = 0
        for i, (x, cx) in enumerate(renders):
            for y, cy in renders[i + 1:]:
                slow = gate_fraction(x, cx, y, cy, scene.thresholds)
                fast = prepared_fraction(prepare(x, cx, scene.thresholds), prepare(y, cy, scene.thresholds))
                scored = cmp.compare(x, cx, y, cy, scene.thresholds).failing_fraction
                assert fast == slow == scored, (scene.name, fast, slow, scored)
                checked += fast > 0
        assert checked  # mistakes do fail against each other and the reference


TEMPLATE = ROOT / "student_template"
ASSIGNMENTS = tuple(COURSE.names())


def _template(assignment):
    return ((TEMPLATE / assignment / "shader.vert").read_text(), (TEMPLATE / assignment / "shader.frag").read_text())


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_untouched_template_gets_only_the_template_hint(grade_folder, write_submission, assignment):
    doc = grade_folder(write_submission({assignment: _template(assignment)}), assignment)
    failed = [s for s in doc["assignments"][0]["scenes"] if not s["passed"] and not s["hidden"]]
    assert failed
    for s in failed:
        assert s["hint"] and s["hint"]["kind"] == "template", (s["name"], s["message"])
        assert s["message"].endswith(" Hint: the render is still the starter template's: " + s["hint"]["text"][
            len("is still the starter template's: "):] + ".")
        assert "Still missing" in s["hint"]["text"]
        assert "% of its pixels" not in s["message"]  # the margins are data, not words


@pytest.mark.parametrize("assignment", ("blinn_phong", "cel"))
def test_a_render_like_the_template_gets_its_hint_not_a_mistakes(grade_folder, write_submission, assignment):
    """Files changed (CRLF, a rewritten comment, a renamed local) but the output still the template's:
    the render matching decides, and names no known mistake."""
    vert, frag = _template(assignment)
    frag = frag.replace("// TODO", "// still to do").replace("\n", "\r\n")
    assert frag != _template(assignment)[1]
    doc = grade_folder(write_submission({assignment: (vert, frag)}), assignment)
    kinds = {s["hint"]["kind"] if s["hint"] else None for s in doc["assignments"][0]["scenes"] if not s["passed"]}
    assert "template" in kinds and "mistake" not in kinds, kinds


def test_hint_margins_are_fields_and_the_sentence_is_plain(grade_folder, write_submission):
    vert, frag = solution("blinn_phong")
    frag = frag.replace("pow(max(dot(n, h), 0.0), shininess)", "pow(dot(n, h), shininess)")
    doc = grade_folder(write_submission({"blinn_phong": (vert, frag)}), "blinn_phong")
    hinted = [s for s in doc["assignments"][0]["scenes"] if s["hint"]]
    assert hinted
    for s in hinted:
        h = s["hint"]
        assert h["kind"] == "mistake" and h["case"] == "pow_of_negative"
        assert 3 * (h["matched_fraction"] + 0.01) <= h["next_best_fraction"] + 0.01  # the rule, from the fields
        assert s["message"].endswith(f" Hint: the render {h['text']}.")
        assert "%" not in h["sentence"]
