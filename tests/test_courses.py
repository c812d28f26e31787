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
from grader.glsl import version_directive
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


def test_there_are_five_example_courses():
    assert [p.name for p in EXAMPLES] == ["eye_space_course", "legacy_course", "travel_course", "webgl1_course",
                                          "webgl_course"]


def test_the_glsl_1x_courses_are_what_they_say():
    """WebGL 1 written with no #version line (read as GLSL ES 1.00), GLSL 1.20 Gouraud with `varying vec4
    color`: both with attribute/varying and gl_FragColor, in the course's own names."""
    webgl1, legacy = Course(ROOT / "examples" / "webgl1_course"), Course(ROOT / "examples" / "legacy_course")
    assert webgl1.load("phong_webgl1").interface.glsl == ("100",)
    assert legacy.load("gouraud").interface.glsl == ("120", "110")
    for course, name in ((webgl1, "phong_webgl1"), (legacy, "gouraud")):
        for folder in (course.solutions_dir / name, course.template_dir / name):
            vert, frag = ((folder / f).read_text() for f in ("shader.vert", "shader.frag"))
            assert "attribute vec3" in vert and "varying" in vert and "gl_FragColor" in frag
            versions = [version_directive(t) for t in (vert, frag)]
            assert versions == ([None, None] if course is webgl1 else [(1, "#version 120")] * 2), (folder, versions)
    assert "precision mediump float;" in (webgl1.solutions_dir / "phong_webgl1" / "shader.frag").read_text()
    assert "varying vec4 color;" in (legacy.solutions_dir / "gouraud" / "shader.vert").read_text()


@pytest.mark.parametrize("home", EXAMPLES, ids=lambda p: p.name)
def test_an_example_course_is_graded_right(home, worker, capsys):
    from grader.reference.command import verify

    course = Course(home)
    (name,) = course.names()
    assert verify(worker, course, [course.load(name)]) == 0, capsys.readouterr().out
    code, a = _grade(course, course.solutions_dir / name, name, worker)
    assert code == 0 and a.status is Status.PASSED and a.score == a.max_score
    cases = sorted(p for p in (course.corpus_dir / name).iterdir() if p.is_dir())  # template.yaml: the template's hint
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
    assert "coverage (a scene shows a configuration" in out  # measured for a course's own names
    if home.name == "travel_course":  # its light is a direction (light.travel_eye): a point light cannot apply
        assert "n/a  a point light" in out and "the interface binds light.travel_eye" in out
    else:  # its light position has no w, so one kind cannot apply
        assert ("n/a  a directional light" in out or "n/a  a point light" in out), out
        assert "the shader cannot tell the kinds apart" in out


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


# --- the travel course: its own file names, a light given as the way it travels, vertex colours ------------------

TRAVEL = ROOT / "examples" / "travel_course"


def _lay_out(folder: Path, names: tuple, source: Path) -> Path:
    """The travel course's solution written into ``folder`` under ``names`` (vertex, fragment)."""
    folder.mkdir(parents=True)
    for name, own in zip(names, ("phong.vert", "phong.frag")):
        (folder / name).write_bytes((source / own).read_bytes())
    return folder


def test_the_travel_course_s_file_names_are_the_ones_asked_for(worker, tmp_path):
    course = Course(TRAVEL)
    solution = course.solutions_dir / "phong_travel"
    assert course.shader_files("phong_travel") == ("phong.vert", "phong.frag")
    # the usual names are not this course's: the student is told the ones it needs, and what the folder holds
    wrong = _lay_out(tmp_path / "wrong" / "phong_travel", ("shader.vert", "shader.frag"), solution).parent
    code, a = _grade(course, wrong, "phong_travel", worker)
    assert code == 1 and a.status is Status.MISSING and a.score == 0
    assert [e.text for e in a.errors] == [
        "phong_travel/: phong.vert and phong.frag are missing (it holds shader.frag, shader.vert); this assignment's "
        "shaders are named phong.vert (the vertex shader) and phong.frag (the fragment shader): rename yours"]
    # one right, one wrong: the missing one is named
    half = _lay_out(tmp_path / "half", ("phong.vert", "fragment.glsl"), solution)
    code, a = _grade(course, half, "phong_travel", worker)
    assert code == 1 and a.status is Status.MISSING
    assert [e.text for e in a.errors] == ["phong.frag: missing (expected phong.frag in your submission; it holds "
                                          "fragment.glsl, phong.vert)"]
    # a compile error is on the student's own phong.frag and line
    broken = _lay_out(tmp_path / "broken", ("phong.vert", "phong.frag"), solution)
    lines = (broken / "phong.frag").read_text().split("\n")
    at = next(i for i, ln in enumerate(lines) if "vec3 c = albedo.rgb;" in ln)
    lines[at] = lines[at].replace(";", "")
    (broken / "phong.frag").write_text("\n".join(lines))
    code, a = _grade(course, broken, "phong_travel", worker)
    assert code == 1 and a.status is Status.COMPILE_ERROR
    assert a.errors[0].file == "phong.frag" and a.errors[0].line in (at + 1, at + 2), a.errors[0]


def test_the_travel_course_s_bundles_handout_and_watch_ask_for_its_files(tmp_path):
    from grader.export.platforms import gradescope_readme, question_files
    from grader.watch.command import WatchSession, shader_filter

    course = Course(TRAVEL)
    a = course.load("phong_travel")
    from grader.handout import render_handout

    handout = (course.assignments_dir / "phong_travel.md").read_text()
    assert handout == render_handout(a), "run 'grader --course examples/travel_course reference build'"
    assert "- Your files: `phong.vert` (the vertex shader) and `phong.frag` (the fragment shader)" in handout
    assert "- mesh: model blob.obj, the vertex colours of the file;" in handout
    assert "- mesh: torus, vertex colours by normal;" in handout
    files = dict((name, data) for name, data, _ in question_files(a.name, a.title, a.files))
    assert b'<pl-file-upload file-names="phong.vert, phong.frag">' in files["questions/phong_travel/question.html"]
    assert "`phong.vert` and `phong.frag` directly" in gradescope_readme([a.name], a.name, course.shader_files)
    assert "each with `phong.vert` and `phong.frag`" in gradescope_readme([a.name], None, course.shader_files)
    session = WatchSession(course.template_dir, None, runner.Options(course), None, None)
    try:
        session.check_path()
        wanted = shader_filter(session.files)
        assert session.files == {"phong.vert", "phong.frag"}
        assert wanted(None, "x/phong_travel/phong.frag") and not wanted(None, "x/phong_travel/shader.frag")
    finally:
        session.close()


def test_the_travel_course_s_light_is_a_direction_and_its_meshes_are_painted(tmp_path):
    import numpy as np

    from grader.course.parse import parse_assignment
    from grader.course.yamlcheck import SceneError
    from grader.draw import mesh_for

    course = Course(TRAVEL)
    a = course.load("phong_travel")
    for scene in a.scenes:
        towards = np.asarray(scene.lights[0].position[:3]) / np.linalg.norm(scene.lights[0].position[:3])
        assert np.allclose(scene.uniforms()["lightTravel"], -(scene.view_matrix[:3, :3] @ towards))
        colours = mesh_for(scene).colors
        assert colours is not None and colours.shape == (len(mesh_for(scene).positions), 4)
    text = course.file("phong_travel").read_text()
    point = text.replace("light: {position: [1.6, 0.9, 0.7, 0.0]", "light: {position: [1.6, 0.9, 0.7, 1.0]")
    with pytest.raises(SceneError, match=r"phong_travel\.yaml:\d+: scenes\[shiny_sphere\]\.light\.position: uniform "
                                         r"lightTravel reads light\.travel_eye, .* light 0 is a point light"):
        parse_assignment(course.file("phong_travel"), point)
    plain = text.replace("vertex_colors: by_normal}", "}")
    with pytest.raises(SceneError, match=r"scenes\[scaled_torus\]\.mesh: attribute color takes the color stream, but "
                                         r"the torus has no vertex colours"):
        parse_assignment(course.file("phong_travel"), plain)
