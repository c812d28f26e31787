"""Course folders: the example courses under examples/ and the skeleton `grader init` writes, graded end to end.

In this process, with no CLI subprocess: each course is a ``Course`` (the verbs get it from ``--course`` or
GRADER_HOME, resolved when they run, so ``grader.cli.main`` runs them here too). Its stored references
verify on this driver, its solution passes, every mistake of its corpus fails, its correct variants pass,
and its student template fails cleanly (no error, no warning).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from conftest import ROOT
from grader import cli, runner
from grader.check.command import exit_status
from grader.course import Course
from grader.result import Status

EXAMPLES = sorted(p for p in (ROOT / "examples").iterdir() if (p / "assignments").is_dir())


def _grade(course: Course, folder: Path, assignment: str, worker):
    """(grader check's exit status, the assignment's result) of ``folder`` graded against ``course``."""
    graded = runner.grade_folder(folder, assignment, runner.Options(course), worker=worker)
    (a,) = graded.result.assignments
    return exit_status(graded.result), a


def _check(course: Path, folder: Path, assignment: str, out: Path) -> tuple[int, dict]:
    """`grader --course COURSE check FOLDER --json OUT`, run in this process: its exit status and document."""
    code = cli.main(["--course", str(course), "check", str(folder), "--assignment", assignment, "--json", str(out)])
    return code, json.loads(out.read_text())["assignments"][0]


def test_there_are_two_example_courses():
    assert [p.name for p in EXAMPLES] == ["eye_space_course", "webgl_course"]


@pytest.mark.parametrize("home", EXAMPLES, ids=lambda p: p.name)
def test_an_example_course_is_graded_right(home, worker, capsys):
    from grader.reference.command import verify

    course = Course(home)
    (name,) = course.names()
    assert verify(worker, course, [course.load(name)]) == 0, capsys.readouterr().out
    code, a = _grade(course, course.solutions_dir / name, name, worker)
    assert code == 0 and a.status is Status.PASSED and a.score == a.max_score
    cases = sorted((course.corpus_dir / name).iterdir())
    mistakes = [c for c in cases if "expect: fail" in (c / "case.yaml").read_text()]
    correct = [c for c in cases if c not in mistakes]
    assert len(mistakes) >= 3 and correct
    for case in cases:
        code, a = _grade(course, case, name, worker)
        if case in mistakes:
            assert code == 1 and a.status is Status.FAILED and a.score < a.max_score, case.name
        else:
            assert code == 0 and a.status is Status.PASSED, (case.name, a.to_json())
    code, a = _grade(course, course.template_dir / name, name, worker)
    assert code == 1 and a.status is Status.FAILED and a.score == 0
    assert a.errors == [] and a.warnings == []


@pytest.mark.parametrize("home", EXAMPLES, ids=lambda p: p.name)
def test_an_example_course_calibrates(home, capsys):
    assert cli.main(["--course", str(home), "calibrate"]) == 0, capsys.readouterr()
    out = capsys.readouterr().out
    assert "UNCAUGHT" not in out
    # coverage is measured for a course's own names; its light position has no w, so one kind cannot apply
    assert "coverage (a scene shows a configuration" in out
    assert "n/a  a directional light" in out and "the shader cannot tell the kinds apart" in out


def test_init_writes_a_course_every_verb_runs_on(tmp_path, capsys):
    course = tmp_path / "new_course"
    assert cli.main(["init", str(course)]) == 0, capsys.readouterr().err
    assert (course / "README.md").is_file() and (course / "assignments" / "lambert.yaml").is_file()
    assert cli.main(["--course", str(course), "reference", "build"]) == 0, capsys.readouterr().err
    assert (course / "assignments" / "lambert.md").is_file()
    code, doc = _check(course, course / "reference" / "solutions" / "lambert", "lambert", tmp_path / "a.json")
    assert code == 0 and doc["status"] == "passed"
    code, doc = _check(course, course / "student_template" / "lambert", "lambert", tmp_path / "b.json")
    assert code == 1 and doc["status"] == "failed" and doc["errors"] == [] and doc["warnings"] == []
    capsys.readouterr()
    code, out = cli.main(["calibrate", "--course", str(course)]), capsys.readouterr().out
    # its claims.yaml is read: every scene's text makes a claim, and each claim is backed by a mistake it catches
    assert code == 0 and (course / "corpus" / "claims.yaml").is_file(), out
    assert "scene texts: 3 claims checked" in out and "NOT CHECKED" not in out, out
    bundle = tmp_path / "bundle"
    assert cli.main(["--course", str(course), "export", "student", "--out", str(bundle)]) == 0, capsys.readouterr().err
    assert (bundle / "assignments" / "lambert.yaml").is_file() and not (bundle / "reference" / "solutions").exists()
    assert not (ROOT / "assignments" / "lambert.yaml").exists()  # the repository's course was left alone
    # without the claims file calibrate checks no text, and says so (it used to say nothing)
    (course / "corpus" / "claims.yaml").unlink()
    code, out = cli.main(["calibrate", "--course", str(course)]), capsys.readouterr().out
    assert code == 0 and "scene texts NOT CHECKED: the corpus has no claims.yaml" in out, out
    assert f"no {course / 'corpus' / 'claims.yaml'}: no scene's \"tests\" text is checked" in out


def test_init_refuses_a_folder_that_is_not_empty(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    assert cli.main(["init", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "not an empty folder" in err and "nothing was written" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


@pytest.mark.parametrize("home", ["missing", "empty", "no_yaml"])
def test_a_folder_that_is_not_a_course_is_refused_and_nothing_written(tmp_path, home, monkeypatch, capsys):
    target = tmp_path / home
    if home != "missing":
        target.mkdir()
    if home == "no_yaml":
        (target / "assignments").mkdir()
    monkeypatch.setenv("GRADER_HOME", str(target))  # read when a verb runs, not when grader is imported
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    for args in (("check", ROOT / "reference" / "solutions"), ("reference", "build"), ("calibrate",)):
        assert cli.main([str(a) for a in args]) == 2, args
        err = capsys.readouterr().err
        assert err.startswith(f"grader: GRADER_HOME={target}") and "Traceback" not in err
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before
