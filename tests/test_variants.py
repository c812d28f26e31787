"""Accepted variants: several reference solutions per assignment, a scene passes when any matches.

Blinn-Phong ships one: the specular term gated by l·n > 0 (the model leaves it ungated). Its
back-lit scene tells them apart, so there a gated shader passes only through the variant's
reference, and abs(n·h) (a highlight on the rim) passes through neither.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest

from conftest import COURSE, ROOT, SOLUTIONS, run_cli
from grader.course.model import MODEL
from grader.course.parse import parse_assignment
from grader.course.yamlcheck import SceneError

CORPUS = ROOT / "tests" / "corpus" / "blinn_phong"
BACK_LIT = "light_from_behind"


def _check(folder: Path, out: Path, env=None) -> tuple[int, dict]:
    r = run_cli("check", folder, "--assignment", "blinn_phong", "--json", out, env=env)
    assert "Traceback" not in r.stdout + r.stderr, r.stderr
    return r.returncode, json.loads(out.read_text())["assignments"][0]


def test_blinn_phong_declares_the_gated_variant_and_ships_its_solution():
    a = COURSE.load("blinn_phong")
    assert [v.name for v in a.variants] == ["gated_specular"]
    assert "l·n" in a.variant("gated_specular").description
    assert (SOLUTIONS / "blinn_phong" / "variants" / "gated_specular" / "shader.frag").is_file()
    # the handout lists it in plain words
    handout = (ROOT / "assignments" / "blinn_phong.md").read_text()
    assert "## Accepted variants" in handout and "**gated_specular**" in handout


def test_the_model_solution_matches_the_model_everywhere(tmp_path):
    code, doc = _check(SOLUTIONS / "blinn_phong", tmp_path / "a.json")
    assert code == 0 and doc["status"] == "passed"
    assert {s["variant"] for s in doc["scenes"] if not s["hidden"]} == {MODEL}


def test_a_gated_shader_passes_the_back_lit_scene_through_the_variant(tmp_path):
    code, doc = _check(CORPUS / "ok_gated_specular_step", tmp_path / "a.json")
    assert code == 0 and doc["status"] == "passed", doc
    by_name = {s["name"]: s for s in doc["scenes"]}
    assert by_name[BACK_LIT]["variant"] == "gated_specular"
    # where the light is in front the two references agree: the model's is compared first and matches
    assert by_name["rotated_camera"]["variant"] == MODEL


def test_the_variant_is_needed_there_the_model_alone_fails_the_gated_shader(tmp_path):
    """The same gated shader, graded with the variant removed from a copy of the course, fails."""
    course = tmp_path / "course"
    for part in ("assignments", "reference", "student_template"):
        shutil.copytree(ROOT / part, course / part)
    yaml_path = course / "assignments" / "blinn_phong.yaml"
    text = yaml_path.read_text()
    start = text.index("variants:")
    end = text.index("\n\n", start)
    yaml_path.write_text(text[:start] + text[end + 2:])
    env = dict(os.environ, GRADER_HOME=str(course))
    code, doc = _check(CORPUS / "ok_gated_specular_step", tmp_path / "b.json", env=env)
    assert code == 1
    by_name = {s["name"]: s for s in doc["scenes"]}
    assert by_name[BACK_LIT]["passed"] is False and "variant" not in by_name[BACK_LIT]
    assert all(s["passed"] for n, s in by_name.items() if n != BACK_LIT)


def test_a_rim_highlight_fails_against_every_reference(tmp_path):
    code, doc = _check(CORPUS / "specular_abs", tmp_path / "a.json")
    assert code == 1
    scene = {s["name"]: s for s in doc["scenes"]}[BACK_LIT]
    assert scene["passed"] is False and scene["failing_fraction"] > 0.05
    assert scene["variant"] in (MODEL, "gated_specular")  # the closer of the two, named
    assert scene["hint"] and scene["hint"]["case"] == "specular_abs"


def test_the_report_names_the_variant_that_matched(tmp_path):
    r = run_cli("check", CORPUS / "ok_gated_specular_step", "--assignment", "blinn_phong", "--report",
                tmp_path / "report")
    assert r.returncode == 0, r.stderr
    assert "pass (variant gated_specular)" in r.stdout
    page = (tmp_path / "report" / "index.html").read_text()
    assert "matched the accepted variant gated_specular" in page
    assert "reference (accepted variant gated_specular)" in page


def _yaml_with(tmp_path, variants: str) -> Path:
    text = (ROOT / "assignments" / "blinn_phong.yaml").read_text()
    start = text.index("variants:")
    end = text.index("\n\n", start)
    path = tmp_path / "assignments" / "blinn_phong.yaml"
    path.parent.mkdir(parents=True)
    path.write_text(text[:start] + variants + text[end:])
    shutil.copytree(ROOT / "assignments" / "models", path.parent / "models")
    return path


@pytest.mark.parametrize("variants, says", [
    ("variants: {model: the same}", "not 'model'"),
    ("variants: {Gated-Specular: zeroed}", "is not a variant name"),
    ("variants: []", "expected a mapping of variant names"),
    ("variants: {gated: {description: x, solution: y}}", "unknown key 'solution'"),
    ("variants: {gated: ''}", "expected text"),
])
def test_a_bad_variants_key_names_the_file_and_line(tmp_path, variants, says):
    path = _yaml_with(tmp_path, variants)
    line = path.read_text().splitlines().index(variants) + 1
    with pytest.raises(SceneError) as exc:
        parse_assignment(path)
    assert f"{path}:{line}:" in str(exc.value) and says in str(exc.value)


def test_reference_build_refuses_a_variant_without_a_solution(tmp_path):
    course = tmp_path / "course"
    shutil.copytree(ROOT / "assignments", course / "assignments")
    shutil.copytree(SOLUTIONS, course / "reference" / "solutions")
    shutil.rmtree(course / "reference" / "solutions" / "blinn_phong" / "variants")
    r = run_cli("reference", "build", "--assignment", "blinn_phong", env=dict(os.environ, GRADER_HOME=str(course)))
    assert r.returncode == 1
    assert "the accepted variant gated_specular has no solution" in r.stderr
    assert "nothing of blinn_phong was written" in r.stderr
    assert not (course / "reference" / "images").exists()


def test_calibrate_says_where_each_variant_differs_and_which_case_needed_it(tmp_path):
    out = tmp_path / "calibrate.json"
    r = run_cli("calibrate", "--assignment", "blinn_phong", "--json", out)
    assert r.returncode == 0, r.stdout + r.stderr
    (report,) = json.loads(out.read_text())["assignments"]
    (variant,) = report["variants"]
    assert variant["name"] == "gated_specular"
    # the back-lit scene is the one that tells the two references apart, by far more than the 1 % limit
    assert list(variant["differs"]) == [BACK_LIT] and variant["differs"][BACK_LIT] > 0.10
    assert variant["matched_by"] == {"ok_gated_specular_step": [BACK_LIT]}
    assert "gated_specular: differs from the model in light_from_behind" in r.stdout
    assert "UNTESTED" not in r.stdout and "no scene tells it from the model" not in r.stdout
