"""No traceback reaches a user, ever; a stale reference is a per-scene note; the document comes first.

A course whose manifest has one corrupted entry (its key no longer matches: the reference reads
as stale, as on a machine that hashed differently) is graded by every verb with the cache off:
each gives its result, names the stale scene, and prints no stack frame. A reader that goes
away (``| head``) ends the output quietly with the real exit status; the grader's own failure
is one line naming a log file, the document already written.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT, copy_solution, course_env, run_cli
from test_watch import Watch, save, wait_for

STALE_SCENE = "rotated_camera"  # of blinn_phong: its manifest entry is corrupted below


def _no_traceback(proc) -> None:
    for text in (proc.stdout or "", proc.stderr or ""):
        assert "Traceback" not in text and 'File "' not in text, text[-2000:]


@pytest.fixture(scope="module")
def stale_course(tmp_path_factory) -> Path:
    """A copy of the course with blinn_phong/rotated_camera's manifest entry corrupted."""
    course = tmp_path_factory.mktemp("stale-course")
    for part in ("assignments", "student_template", "reference/solutions", "reference/images"):
        shutil.copytree(ROOT / part, course / part)
    (course / "reference" / "mistakes").symlink_to(ROOT / "reference" / "mistakes")
    manifest = course / "reference" / "images" / "manifest.json"
    doc = json.loads(manifest.read_text())
    doc["images"][f"blinn_phong/{STALE_SCENE}"]["key"] = "0" * 64
    manifest.write_text(json.dumps(doc, indent=2))
    return course


def _env(course: Path) -> dict:
    return dict(course_env(course), GRADER_NO_CACHE="1")


def test_check_notes_the_stale_scene_in_every_output(stale_course, tmp_path):
    sub = copy_solution("blinn_phong", tmp_path / "sub" / "blinn_phong").parent
    out = tmp_path / "result.json"
    proc = run_cli("check", sub, "--assignment", "blinn_phong", "--json", out, "--report", tmp_path / "report",
                   "--junit", tmp_path / "junit.xml", "--gradescope", tmp_path / "gs.json", env=_env(stale_course))
    _no_traceback(proc)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (a,) = json.loads(out.read_text())["assignments"]
    stale = [s["name"] for s in a["scenes"] if s.get("stale_reference")]
    assert stale == [STALE_SCENE] and a["passed"] and not a["warnings"]
    assert f"the stored reference images of {STALE_SCENE} are out of date" in proc.stdout
    assert "reference image is out of date" in (tmp_path / "report" / "index.html").read_text()
    gradescope = json.loads((tmp_path / "gs.json").read_text())
    assert any("reference image is out of date" in t.get("output", "") for t in gradescope["tests"])


def test_the_untouched_template_gets_a_result(stale_course, tmp_path):
    out = tmp_path / "result.json"
    proc = run_cli("check", stale_course / "student_template", "--json", out, env=_env(stale_course))
    _no_traceback(proc)
    assert proc.returncode == 1
    doc = json.loads(out.read_text())
    assert doc["assignments"] and all(a["status"] in ("failed", "passed") for a in doc["assignments"])


def test_grade_and_export_with_a_stale_reference(stale_course, tmp_path):
    klass = tmp_path / "class"
    copy_solution("blinn_phong", klass / "alice" / "blinn_phong")
    proc = run_cli("grade", klass, "--out", tmp_path / "out", "--assignment", "blinn_phong", env=_env(stale_course))
    _no_traceback(proc)
    assert proc.returncode == 0, proc.stderr
    (a,) = json.loads((tmp_path / "out" / "alice" / "result.json").read_text())["assignments"]
    assert [s["name"] for s in a["scenes"] if s.get("stale_reference")] == [STALE_SCENE]
    # a platform bundle without the solutions could not render it: refused, in words
    proc = run_cli("export", "gradescope", "--out", tmp_path / "a.zip", env=_env(stale_course))
    _no_traceback(proc)
    assert proc.returncode == 2 and f"blinn_phong/{STALE_SCENE}" in proc.stderr
    proc = run_cli("export", "gradescope", "--out", tmp_path / "b.zip", "--include-solutions", "--no-measure-memory",
                   env=_env(stale_course))
    _no_traceback(proc)
    assert proc.returncode == 0 and (tmp_path / "b.zip").is_file()


def test_watch_notes_the_stale_scene(stale_course, tmp_path, monkeypatch):
    monkeypatch.setenv("GRADER_HOME", str(stale_course))
    folder = copy_solution("blinn_phong", tmp_path / "mine")
    with Watch(folder, tmp_path / "result.json", "--report", tmp_path / "report") as w:
        (a,) = w.document(1)["assignments"]
        assert [s["name"] for s in a["scenes"] if s.get("stale_reference")] == [STALE_SCENE]
        assert a["passed"]
    assert "Traceback" not in w.stdout + w.stderr


def endless_loop(frag: str) -> str:
    """A fragment shader whose loop never ends on its own (llvmpipe stops it after 65,535 iterations per
    fragment: seconds a scene, far past any scene's time limit); its result is used, so it is not removed."""
    return frag.replace("void main()\n{\n", "void main()\n{\n    float acc = 0.0;\n"
                        "    for (int i = 0; i >= 0; i++) { acc += 1.0; if (acc < -1.0) break; }\n"
                        "    if (acc < 0.5) discard;\n", 1)


def test_watch_survives_a_shader_that_never_finishes(tmp_path):
    folder = copy_solution("blinn_phong", tmp_path / "mine")
    good = (folder / "shader.frag").read_text()
    looping = endless_loop(good)
    assert looping != good
    with Watch(folder, tmp_path / "result.json") as w:
        assert w.document(1)["assignments"][0]["passed"]
        save(folder / "shader.frag", looping)
        (a,) = w.document(2)["assignments"]
        assert a["status"] == "timed_out", a["status"]
        save(folder / "shader.frag", good)
        (a,) = w.document(3)["assignments"]
        assert a["status"] == "passed"
    assert "Traceback" not in w.stdout + w.stderr and "internal error" not in w.stdout + w.stderr


def test_a_corrupt_manifest_is_said_once_and_everything_reads_stale(stale_course, tmp_path):
    course = tmp_path / "course"
    shutil.copytree(stale_course, course, symlinks=True)
    (course / "reference" / "images" / "manifest.json").write_text('{"images": {"blinn_phong/x": ')
    proc = run_cli("reference", "verify", "--assignment", "cel", env=_env(course))
    _no_traceback(proc)
    assert proc.returncode == 1 and "manifest.json:1: cannot be read" in proc.stderr
    assert "STALE  cel/" in proc.stdout


@pytest.mark.parametrize("reader, lines", [("head -3", 3), ("true", 0)])
def test_a_closed_pipe_ends_quietly_with_the_real_exit_status(tmp_path, reader, lines):
    """``grader check | head -3`` (the table of every assignment: more than a pipe's first write) and a
    reader gone before the first line (``| true``): no BrokenPipeError, the grade's exit status, the JSON."""
    out = tmp_path / "result.json"
    script = (f"{sys.executable} -m grader check student_template --json {out} | {reader}; "
              f"echo \"status=${{PIPESTATUS[0]}}\"")
    proc = subprocess.run(["bash", "-c", script], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.stdout.splitlines()[lines:] == ["status=1"], proc.stdout + proc.stderr
    assert "Error" not in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
    assert {a["status"] for a in json.loads(out.read_text())["assignments"]} == {"failed"}


def test_an_internal_error_is_one_line_naming_a_log_and_the_document_is_kept(tmp_path, monkeypatch, capsys):
    """The grader's own bug (here: the table printer raises) costs the student nothing already decided."""
    from grader import cli
    from grader.check import command

    def broken(*args, **kwargs):
        raise AttributeError("'str' object has no attribute 'where'")

    monkeypatch.setattr(command, "print_table", broken)
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    sub = copy_solution("blinn_phong", tmp_path / "sub")
    out = tmp_path / "result.json"
    status = cli.main(["check", str(sub), "--assignment", "blinn_phong", "--json", str(out)])
    err = capsys.readouterr().err
    assert status == 2
    (line,) = [x for x in err.splitlines() if "internal error" in x]
    assert "the grader's fault" in line and "AttributeError" in line
    logs = list((tmp_path / "state" / "shader-grader" / "errors").glob("*.log"))
    assert len(logs) == 1 and str(logs[0]) in line
    assert "Traceback" in logs[0].read_text() and "Traceback" not in err
    assert json.loads(out.read_text())["assignments"][0]["passed"] is True


def test_a_solution_without_version_is_a_message_naming_its_file(tmp_path):
    course = tmp_path / "course"
    for part in ("assignments", "reference/solutions"):
        shutil.copytree(ROOT / part, course / part)
    frag = course / "reference" / "solutions" / "phong" / "shader.frag"
    frag.write_text("\n".join(line for line in frag.read_text().splitlines() if not line.startswith("#version")))
    proc = run_cli("reference", "build", "--assignment", "phong", "--no-handouts", env=_env(course), cwd=course)
    _no_traceback(proc)
    assert proc.returncode != 0
    assert "reference/solutions/phong/shader.frag:" in proc.stderr and "#version" in proc.stderr, proc.stderr


HOSTILE = [  # (name, args, files to lay out under tmp, exit statuses allowed)
    ("check a missing folder", ["check", "{tmp}/nowhere"], {}, {2}),
    ("check a file", ["check", "{tmp}/a.txt"], {"a.txt": "x"}, {2}),
    ("check binary shaders", ["check", "{tmp}/s", "--assignment", "blinn_phong"],
     {"s/shader.vert": b"\x00\xff\xfe" * 100, "s/shader.frag": b"\x89PNG\r\n\x1a\n"}, {1}),
    ("check an empty folder", ["check", "{tmp}/empty"], {"empty/.keep": ""}, {2}),
    ("check to an unwritable JSON", ["check", "{tmp}/s", "--assignment", "blinn_phong", "--json", "/proc/x/y.json"],
     {"s/shader.vert": "", "s/shader.frag": ""}, {2}),
    ("grade a missing class", ["grade", "{tmp}/nobody", "--out", "{tmp}/out"], {}, {2}),
    ("grade a zip that is not one", ["grade", "{tmp}/class.zip", "--out", "{tmp}/out"], {"class.zip": "PK no"}, {2}),
    ("stress garbage", ["stress", "{tmp}/s", "--assignment", "blinn_phong"],
     {"s/shader.vert": "garbage", "s/shader.frag": "garbage"}, {0, 1, 2}),
    ("stress an unknown assignment", ["stress", "{tmp}", "--assignment", "nope"], {}, {2}),
    ("merge missing shards", ["merge", "{tmp}/a", "{tmp}/b", "--out", "{tmp}/m"], {}, {2}),
    ("export to an unwritable place", ["export", "student", "--out", "/proc/x/bundle"], {}, {2}),
    ("init into a file", ["init", "{tmp}/a.txt"], {"a.txt": "x"}, {2}),
    ("design an unknown assignment", ["design", "--assignment", "nope"], {}, {2}),
    ("calibrate an unknown assignment", ["calibrate", "--assignment", "nope"], {}, {2}),
    ("verify an unknown assignment", ["reference", "verify", "--assignment", "nope"], {}, {2}),
    ("watch a missing folder", ["watch", "{tmp}/nowhere"], {}, {2}),
]


@pytest.mark.parametrize("name, args, files, statuses", HOSTILE, ids=[h[0] for h in HOSTILE])
def test_every_verb_on_hostile_input_answers_in_words(name, args, files, statuses, tmp_path):
    for rel, data in files.items():
        p = tmp_path / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(data if isinstance(data, bytes) else data.encode())
    proc = run_cli(*[a.format(tmp=tmp_path) for a in args], timeout=240)
    _no_traceback(proc)
    assert proc.returncode in statuses, (proc.returncode, proc.stdout[-1500:], proc.stderr[-1500:])
    assert (proc.stdout + proc.stderr).strip(), "an answer in words"


def test_a_broken_yaml_course_is_a_message_for_every_verb(tmp_path):
    course = tmp_path / "course"
    shutil.copytree(ROOT / "assignments", course / "assignments")
    (course / "assignments" / "cel.yaml").write_text("assignment: cel\nscenes: [\n  {name: a\n")
    sub = copy_solution("blinn_phong", tmp_path / "sub" / "blinn_phong").parent
    for args in (["check", sub], ["reference", "verify"], ["calibrate", "--assignment", "cel"],
                 ["grade", tmp_path / "sub", "--out", tmp_path / "out"], ["export", "student", "--out", tmp_path / "b"]):
        proc = run_cli(*args, env=_env(course))
        _no_traceback(proc)
        assert proc.returncode == 2 and "cel.yaml:" in proc.stderr, (args, proc.stderr[-1500:])
