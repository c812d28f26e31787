"""The course as a value (grader/course/): a course folder built in tmp_path, read and graded in this process.

No CLI subprocess and no GRADER_HOME: a test names its course by building a ``Course(home)``. Most of
these need no GL at all (names, loading and its cache, pickling, file:line errors, what is no course,
that nothing reads the environment at import); the last ones grade through the session's worker.
"""

from __future__ import annotations

import ast
import json
import os
import pickle
import shutil
from pathlib import Path

import pytest

from conftest import COURSE, ROOT
from grader import runner
from grader.check.command import exit_status
from grader.course import Course
from grader.course.yamlcheck import SceneError
from grader.corpus import load_corpus

SKELETON = ROOT / "grader" / "init" / "skeleton"  # a whole course: one assignment, its solution, template, corpus

ONE_SCENE = """\
assignment: {name}
title: {title}
order: {order}
interface:
  attributes: {{a_position: position, a_normal: normal}}
  uniforms:
    u_model: {{type: mat4, value: model_matrix}}
    u_view: {{type: mat4, value: view_matrix}}
    u_projection: {{type: mat4, value: projection_matrix}}
    u_kd: {{type: vec3, value: material.Kd}}
scenes:
  - name: sphere
    mesh: {{kind: uv_sphere}}
    camera: {{eye: [0, 0, 3]}}
    material: {{Kd: [0.5, 0.5, 0.5]}}
"""


def _course(home: Path, **assignments: tuple[str, int]) -> Course:
    """A course folder of one-scene assignments: {name: (title, order)}."""
    (home / "assignments").mkdir(parents=True)
    for name, (title, order) in assignments.items():
        (home / "assignments" / f"{name}.yaml").write_text(ONE_SCENE.format(name=name, title=title, order=order))
    return Course(home)


def _skeleton(home: Path) -> Course:
    shutil.copytree(SKELETON, home)
    return Course(home)


# --- the value ------------------------------------------------------------------------------------------

def test_its_folders_and_names(tmp_path):
    course = _course(tmp_path / "c", zeta=("Z", 1), alpha=("A", 2), beta=("B", 1))
    assert course.names() == ["beta", "zeta", "alpha"]  # by order:, then by name
    assert course.assignments_dir == tmp_path / "c" / "assignments"
    assert course.file("beta") == tmp_path / "c" / "assignments" / "beta.yaml"
    assert (course.solutions_dir, course.images_dir, course.mistakes_dir) == tuple(
        tmp_path / "c" / "reference" / part for part in ("solutions", "images", "mistakes"))
    assert course.template_dir == tmp_path / "c" / "student_template"
    assert course.corpus_dir == tmp_path / "c" / "corpus"  # the default where neither exists
    assert COURSE.corpus_dir == ROOT / "tests" / "corpus"  # the repository keeps its corpus with the tests
    assert Course.builtin() == COURSE and Course(str(ROOT)) == COURSE and hash(Course(ROOT)) == hash(COURSE)
    assert course.load("alpha").title == "A" and course.load("alpha").scenes[0].name == "sphere"


def test_load_parses_again_only_when_the_yaml_changed(tmp_path):
    """grader grade and grader watch grade the same assignment over and over: an unchanged file gives the
    parse already made, a changed one is read again, a broken one says where."""
    course = _course(tmp_path / "c", one=("First", 0))
    path = course.file("one")
    first = course.load("one")
    assert course.load("one") is first
    assert Course(course.home).load("one") is not first  # the cache is the value's own, not a global
    path.write_text(path.read_text().replace("title: First", "title: Second"))
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))  # a coarse clock must not hide the edit
    again = course.load("one")
    assert again is not first and again.title == "Second"
    assert course.load("one") is again
    path.write_text("assignment: [")
    with pytest.raises(SceneError, match=r"one\.yaml:2: YAML syntax error"):
        course.load("one")


def test_an_unknown_or_misnamed_assignment_is_refused(tmp_path):
    course = _course(tmp_path / "c", one=("First", 0), two=("Second", 0))
    with pytest.raises(SceneError, match=r"unknown assignment 'three' \(have: one, two\)"):
        course.load("three")
    course.file("two").write_text(course.file("two").read_text().replace("assignment: two", "assignment: one"))
    with pytest.raises(SceneError) as exc:
        course.load("two")
    assert str(exc.value) == f"{course.file('two')}:1: 'assignment: one' must match the file name 'two'"


def test_a_yaml_error_names_the_file_and_line(tmp_path):
    course = _course(tmp_path / "c", one=("First", 0))
    text = course.file("one").read_text().replace("    material: {Kd: [0.5, 0.5, 0.5]}",
                                                  "    material: {Kd: [0.5, 0.5]}")
    course.file("one").write_text(text)
    line = text.splitlines().index("    material: {Kd: [0.5, 0.5]}") + 1
    with pytest.raises(SceneError) as exc:
        course.load("one")
    assert str(exc.value).startswith(f"{course.file('one')}:{line}: scenes[sphere].material.Kd: expected a list of 3")


def test_a_course_pickles_without_its_cache(tmp_path):
    """Worker jobs take ``course=``: it crosses the pipe as its folder alone, and loads there afresh."""
    course = _course(tmp_path / "c", one=("First", 0))
    course.load("one")
    assert course._loaded
    data = pickle.dumps(course)
    assert b"First" not in data and len(data) < 300
    back = pickle.loads(data)
    assert back == course and back.home == course.home and back._loaded == {}
    assert back.load("one").title == "First"
    with pytest.raises(AttributeError):
        course.home = tmp_path  # frozen


@pytest.mark.parametrize("home", ["missing", "empty", "no_yaml"])
def test_a_folder_that_is_not_a_course_says_why(tmp_path, home):
    target = tmp_path / home
    if home != "missing":
        target.mkdir()
    if home == "no_yaml":
        (target / "assignments").mkdir()
    problem = Course(target).problem("--course ")
    assert problem.startswith(f"--course {target}")
    assert {"missing": "no such folder", "empty": "has no assignments/ folder",
            "no_yaml": "holds no assignment (.yaml) files"}[home] in problem
    assert Course(SKELETON).problem() is None and COURSE.problem() is None


def test_nothing_reads_the_environment_at_import():
    """Where the course lives is no global state: no module of the package reads os.environ when it is
    imported (only inside functions, when asked), and GRADER_HOME is read in one place, grader/cli.py."""
    package = ROOT / "grader"
    at_import, grader_home = [], []
    for path in sorted(package.rglob("*.py")):
        tree = ast.parse(path.read_text(), str(path))
        where = path.relative_to(ROOT).as_posix()

        def visit(node, top: bool) -> None:
            for child in ast.iter_child_nodes(node):
                inside = top and not isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
                if top and isinstance(child, ast.Attribute) and child.attr in ("environ", "getenv"):
                    at_import.append(f"{where}:{child.lineno}")
                if isinstance(child, ast.Constant) and child.value == "GRADER_HOME":
                    grader_home.append(where)
                visit(child, inside)

        visit(tree, True)
    assert at_import == []
    assert grader_home == ["grader/cli.py"]


def test_the_cli_takes_the_course_from_the_flag_or_the_environment(tmp_path, monkeypatch, capsys):
    """Resolved once, when a verb runs (so a test may set it in-process): --course, else GRADER_HOME, else the
    grader's own folder; every verb but init refuses a folder that is not a course, before anything is written."""
    from grader import cli

    monkeypatch.delenv("GRADER_HOME", raising=False)
    assert cli.resolve_course(None) == (COURSE, "the grader's folder ")
    monkeypatch.setenv("GRADER_HOME", str(tmp_path / "elsewhere"))
    assert cli.resolve_course(None) == (Course(tmp_path / "elsewhere"), "GRADER_HOME=")
    assert cli.resolve_course(str(SKELETON)) == (Course(SKELETON), "--course ")
    before = sorted(tmp_path.rglob("*"))
    for verb, *rest in (["check", str(ROOT / "reference" / "solutions")], ["reference", "build"], ["calibrate"]):
        assert cli.main([verb, *rest]) == 2
        assert capsys.readouterr().err.startswith(f"grader: GRADER_HOME={tmp_path / 'elsewhere'}: no such folder")
        for argv in (["--course", str(tmp_path), verb, *rest], [verb, "--course", str(tmp_path), *rest]):
            assert cli.main(argv) == 2  # the flag before the verb or after it
            assert capsys.readouterr().err.startswith(f"grader: --course {tmp_path} is not a course folder")
    assert sorted(tmp_path.rglob("*")) == before


# --- graded in this process -----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def built(tmp_path_factory, worker):
    """The skeleton course copied to tmp_path with its references built by `grader reference build`'s own
    function, in this process, through the session's worker (the course crosses to it pickled)."""
    from grader.reference.command import build

    course = _skeleton(tmp_path_factory.mktemp("course") / "lambert_course")
    assert build(worker, course, [course.load("lambert")], handouts=True) == 0
    return course


def test_references_build_and_verify_in_process(built, worker, capsys):
    from grader.reference.command import verify

    manifest = json.loads((built.images_dir / "manifest.json").read_text())
    scenes = [s.name for s in built.load("lambert").scenes]
    assert sorted(manifest["images"]) == sorted(f"lambert/{s}" for s in scenes)
    assert all((built.images_dir / "lambert" / f"{s}.png").is_file() for s in scenes)
    assert (built.assignments_dir / "lambert.md").is_file()  # the handout, beside its YAML
    assert not (ROOT / "reference" / "images" / "lambert").exists()  # nothing written to the repository's
    capsys.readouterr()
    assert verify(worker, built, [built.load("lambert")]) == 0
    out = capsys.readouterr().out
    assert out.count("OK     lambert/") == len(scenes) and "STALE" not in out


def _grade(course: Course, folder: Path, worker, assignment: str = "lambert"):
    graded = runner.grade_folder(folder, assignment, runner.Options(course), worker=worker)
    (a,) = graded.result.assignments
    return exit_status(graded.result), a


def test_a_course_in_tmp_path_is_graded_in_process(built, worker, tmp_path):
    """The solution passes against its current references, the starter template fails cleanly, each corpus
    mistake fails and the correct variant passes: the course's logic, with no CLI and no GRADER_HOME."""
    code, a = _grade(built, built.solutions_dir / "lambert", worker)
    assert code == 0 and a.passed and a.score == a.max_score == 5
    assert not any(s.stale_reference for s in a.scenes)
    code, a = _grade(built, built.template_dir / "lambert", worker)
    assert code == 1 and not a.passed and a.score == 0 and not a.errors and not a.warnings
    cases = load_corpus("lambert", built.corpus_dir)
    assert {c.name for c in cases if not c.correct} == {"light_not_in_eye_space", "normal_not_normalised",
                                                        "normal_model_view"}
    for case in cases:
        code, a = _grade(built, case.path, worker)
        assert (code, a.passed) == ((0, True) if case.correct else (1, False)), case.name
