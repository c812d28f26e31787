"""Course folders: the example courses under examples/ and the skeleton `grader init` writes, graded end to end.

Each runs the real CLI with GRADER_HOME pointing at the course: its stored references verify
on this driver, its solution passes, every mistake of its corpus fails, its correct variants
pass, and its student template fails cleanly (no error, no warning).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from conftest import ROOT, course_env, run_cli

EXAMPLES = sorted(p for p in (ROOT / "examples").iterdir() if (p / "assignments").is_dir())



def _grade(course: Path, folder: Path, assignment: str, out: Path) -> tuple[int, dict]:
    r = run_cli("check", folder, "--assignment", assignment, "--json", out, env=course_env(course))
    assert "Traceback" not in r.stderr + r.stdout, r.stderr
    return r.returncode, json.loads(out.read_text())["assignments"][0]


def test_there_are_two_example_courses():
    assert [p.name for p in EXAMPLES] == ["eye_space_course", "webgl_course"]


@pytest.mark.parametrize("course", EXAMPLES, ids=lambda p: p.name)
def test_an_example_course_is_graded_right(course, tmp_path):
    r = run_cli("reference", "verify", env=course_env(course))
    assert r.returncode == 0, r.stdout + r.stderr
    (name,) = [p.stem for p in (course / "assignments").glob("*.yaml")]
    code, doc = _grade(course, course / "reference" / "solutions" / name, name, tmp_path / "solution.json")
    assert code == 0 and doc["status"] == "passed" and doc["score"] == doc["max_score"]
    cases = sorted((course / "corpus" / name).iterdir())
    mistakes = [c for c in cases if "expect: fail" in (c / "case.yaml").read_text()]
    correct = [c for c in cases if c not in mistakes]
    assert len(mistakes) >= 3 and correct
    for case in cases:
        code, doc = _grade(course, case, name, tmp_path / f"{case.name}.json")
        if case in mistakes:
            assert code == 1 and doc["status"] == "failed" and doc["score"] < doc["max_score"], case.name
        else:
            assert code == 0 and doc["status"] == "passed", (case.name, doc)
    code, doc = _grade(course, course / "student_template" / name, name, tmp_path / "template.json")
    assert code == 1 and doc["status"] == "failed" and doc["score"] == 0
    assert doc["errors"] == [] and doc["warnings"] == []


@pytest.mark.parametrize("course", EXAMPLES, ids=lambda p: p.name)
def test_an_example_course_calibrates(course):
    r = run_cli("calibrate", env=course_env(course))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "UNCAUGHT" not in r.stdout
    # coverage is measured for a course's own names; its light position has no w, so one kind cannot apply
    assert "coverage (a scene shows a configuration" in r.stdout
    assert "n/a  a directional light" in r.stdout and "the shader cannot tell the kinds apart" in r.stdout


def test_init_writes_a_course_every_verb_runs_on(tmp_path):
    course = tmp_path / "new_course"
    r = run_cli("init", course)
    assert r.returncode == 0, r.stderr
    assert (course / "README.md").is_file() and (course / "assignments" / "lambert.yaml").is_file()
    env = course_env(course)
    r = run_cli("reference", "build", env=env)
    assert r.returncode == 0, r.stderr
    assert (course / "assignments" / "lambert.md").is_file()
    code, doc = _grade(course, course / "reference" / "solutions" / "lambert", "lambert", tmp_path / "a.json")
    assert code == 0 and doc["status"] == "passed"
    code, doc = _grade(course, course / "student_template" / "lambert", "lambert", tmp_path / "b.json")
    assert code == 1 and doc["status"] == "failed" and doc["errors"] == [] and doc["warnings"] == []
    r = run_cli("calibrate", env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    bundle = tmp_path / "bundle"
    r = run_cli("export", "student", "--out", bundle, env=env)
    assert r.returncode == 0, r.stderr
    assert (bundle / "assignments" / "lambert.yaml").is_file() and not (bundle / "reference" / "solutions").exists()


def test_init_refuses_a_folder_that_is_not_empty(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    r = run_cli("init", tmp_path)
    assert r.returncode == 2 and "not an empty folder" in r.stderr and "nothing was written" in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


@pytest.mark.parametrize("home", ["missing", "empty", "no_yaml"])
def test_a_folder_that_is_not_a_course_is_refused_and_nothing_written(tmp_path, home):
    target = tmp_path / home
    if home != "missing":
        target.mkdir()
    if home == "no_yaml":
        (target / "assignments").mkdir()
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    for args in (("check", ROOT / "reference" / "solutions"), ("reference", "build"), ("calibrate",)):
        r = run_cli(*args, env=course_env(target))
        assert r.returncode == 2, (args, r.stderr)
        assert r.stderr.startswith(f"grader: GRADER_HOME={target}") and "Traceback" not in r.stderr
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before
