"""`grader check` as a student runs it: exit statuses, the JSON document, the flat layout (issue 2)."""

from __future__ import annotations

import json

import pytest
import os


from conftest import ASSIGNMENTS, ROOT, copy_solution, run_cli

DOC_KEYS = {"grader_version": str, "renderer": str, "assignments": list}
ASSIGNMENT_KEYS = {"name": str, "passed": bool, "score": (int, float), "max_score": (int, float), "errors": list,
                   "warnings": list, "scenes": list}
SCENE_KEYS = {"name": str, "passed": bool, "points": (int, float), "max_points": (int, float), "resolution": list,
              "message": str}


def _check_document(doc: dict) -> None:
    for key, kind in DOC_KEYS.items():
        assert isinstance(doc[key], kind), key
    for a in doc["assignments"]:
        for key, kind in ASSIGNMENT_KEYS.items():
            assert isinstance(a[key], kind), key
        for s in a["scenes"]:
            for key, kind in SCENE_KEYS.items():
                assert isinstance(s[key], kind), key
            assert s["ssim"] is None or isinstance(s["ssim"], float)
            assert len(s["resolution"]) == 2


def test_exit_0_and_json_for_a_correct_submission(tmp_path):
    sub = tmp_path / "sub"
    copy_solution("cel", sub / "cel")
    out = tmp_path / "result.json"
    p = run_cli("check", sub, "--assignment", "cel", "--json", out)
    assert p.returncode == 0, p.stdout + p.stderr
    doc = json.loads(out.read_text())
    _check_document(doc)
    assert [a["name"] for a in doc["assignments"]] == ["cel"]
    assert "llvmpipe" in doc["renderer"] or doc["renderer"]
    assert "cel" in p.stdout and "PASSED" in p.stdout and "Traceback" not in p.stderr


def test_absent_assignments_are_not_submitted_with_0_points(tmp_path):
    sub = tmp_path / "sub"
    copy_solution("cel", sub / "cel")
    p = run_cli("check", sub, "--json", "-")
    assert p.returncode == 1  # the work is not complete
    doc = json.loads(p.stdout)
    _check_document(doc)
    by_name = {a["name"]: a for a in doc["assignments"]}
    assert list(by_name) == list(ASSIGNMENTS) and by_name["cel"]["passed"]  # every assignment of the course
    missing = [n for n in ASSIGNMENTS if n != "cel"]
    for name in missing:
        assert by_name[name]["status"] == "not_submitted" and by_name[name]["score"] == 0
        assert all(s["points"] == 0 and s["message"] == "not submitted" for s in by_name[name]["scenes"])
    top = sum(a["max_score"] for a in doc["assignments"])
    cel = by_name["cel"]["score"]
    assert (f"total {cel:g}/{top:g} points; 1 of {len(ASSIGNMENTS)} assignment(s) passed, {len(missing)} not "
            f"submitted") in p.stderr
    assert p.stderr.count("NOT SUBMITTED") == len(missing)
    # what the student's README says of it is what happened: not submitted, 0 points, exit status 1
    readme = " ".join((ROOT / "student_template" / "README.md").read_text().split())
    assert 'graded "not submitted", 0 points, and the exit status is then 1' in readme
    assert "skipped with" not in readme


def test_exit_1_for_a_mistake_and_json_on_stdout(tmp_path):
    sub = copy_solution("blinn_phong", tmp_path / "flat")
    frag = sub / "shader.frag"
    frag.write_text(frag.read_text().replace("vec3 n = normalize(enorm);", "vec3 n = enorm;"))
    p = run_cli("check", sub, "--assignment", "blinn_phong", "--json", "-")
    assert p.returncode == 1
    doc = json.loads(p.stdout)  # stdout holds only the document; the table went to stderr
    _check_document(doc)
    assert doc["assignments"][0]["passed"] is False
    assert "blinn_phong" in p.stderr and "fail" in p.stderr


def test_exit_1_for_a_compile_error(tmp_path):
    sub = copy_solution("phong", tmp_path / "s" / "phong")
    (sub / "shader.frag").write_text("#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1) }\n")
    out = tmp_path / "r.json"
    p = run_cli("check", tmp_path / "s", "--json", out)
    assert p.returncode == 1
    doc = json.loads(out.read_text())
    phong = next(a for a in doc["assignments"] if a["name"] == "phong")
    assert phong["status"] == "compile_error"
    assert any(e.startswith("phong/shader.frag:3:") for e in phong["errors"])
    assert "phong/shader.frag:3:" in p.stdout


def test_exit_2_for_a_missing_folder(tmp_path):
    p = run_cli("check", tmp_path / "nope", "--json", tmp_path / "r.json")
    assert p.returncode == 2
    assert "no such folder" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "r.json").exists()  # PATH does not exist: no document


def test_exit_2_for_an_unknown_assignment_still_writes_the_document(tmp_path):
    out = tmp_path / "r.json"
    p = run_cli("check", tmp_path, "--assignment", "gouraud", "--json", out)
    assert p.returncode == 2
    assert "unknown assignment 'gouraud'" in p.stderr
    doc = json.loads(out.read_text())
    assert doc["assignments"] == [] and doc["errors"]


def test_exit_2_for_a_folder_without_assignments(tmp_path):
    (tmp_path / "notes.txt").write_text("hello")
    p = run_cli("check", tmp_path)
    assert p.returncode == 2
    assert "no assignment folders found" in p.stderr


def test_flat_folder_is_told_how_to_lay_out_its_files(tmp_path):
    copy_solution("phong", tmp_path)
    p = run_cli("check", tmp_path)
    assert p.returncode == 2 and "holds shader.vert, shader.frag at its top" in p.stderr
    assert f"in a folder named after it ({', '.join(n + '/' for n in ASSIGNMENTS)})" in p.stderr
    assert str(tmp_path) not in p.stderr  # in the student's terms, not the machine's paths
    assert "to check these files as one assignment, add --assignment NAME" in p.stderr
    assert run_cli("check", tmp_path, "--assignment", "phong").returncode == 0
    # the assignment's own folder, checked by itself: the flag is named with the folder's name
    copy_solution("phong", tmp_path / "mine" / "phong")
    p = run_cli("check", ".", cwd=tmp_path / "mine" / "phong")
    assert p.returncode == 2 and "to check this folder as the phong assignment, add --assignment phong" in p.stderr


def test_compile_errors_name_the_file_as_typed_from_the_working_folder(tmp_path):
    """The terminal prints the path the student can open from their shell; the JSON keeps it relative to
    the submission (other tools read diagnostics[].file)."""
    sub = copy_solution("phong", tmp_path / "work" / "s" / "phong")
    (sub / "shader.frag").write_text("#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1) }\n")
    out = tmp_path / "r.json"
    p = run_cli("check", "s", "--json", out, cwd=tmp_path / "work")
    assert p.returncode == 1
    assert "error: s/phong/shader.frag:3:" in p.stdout, p.stdout
    phong = next(a for a in json.loads(out.read_text())["assignments"] if a["name"] == "phong")
    assert phong["diagnostics"][0]["file"] == "phong/shader.frag"
    assert any(e.startswith("phong/shader.frag:3:") for e in phong["errors"])
    p = run_cli("check", "../s", "--assignment", "phong", cwd=tmp_path / "work" / "elsewhere"
                if (tmp_path / "work" / "elsewhere").mkdir() is None else None)
    assert "error: ../s/phong/shader.frag:3:" in p.stdout, p.stdout  # outside the working folder: as typed


def test_upload_shapes_get_messages_in_the_students_terms(tmp_path):
    from grader.submission import SubmissionError, locate, read_sources

    known = ["blinn_phong", "phong", "cel", "multi_light"]
    wrapped = tmp_path / "wrapped"
    copy_solution("cel", wrapped / "my-shaders" / "cel")
    (wrapped / "__MACOSX").mkdir()  # what a macOS zip carries beside it
    entries = locate(wrapped, known)
    assert [(e.assignment, e.label) for e in entries] == [("cel", "my-shaders/cel/")]
    wrong = tmp_path / "wrong"
    (wrong / "cel").mkdir(parents=True)
    (wrong / "cel" / "vertex.glsl").write_text("x")
    (wrong / "cel" / "fragment.glsl").write_text("x")
    problems = read_sources(locate(wrong, known)[0]).problems
    assert problems == ["cel/: shader.vert and shader.frag are missing (it holds fragment.glsl, vertex.glsl); this "
                        "assignment's shaders are named shader.vert (the vertex shader) and shader.frag (the fragment "
                        "shader): rename yours"]
    other = tmp_path / "other"
    copy_solution("cel", other / "blinn_phong")
    with pytest.raises(SubmissionError, match=r"this is the phong assignment, but your submission holds shaders "
                                              r"only in blinn_phong/"):
        locate(other, ["phong"], "phong", others=["blinn_phong", "cel", "multi_light"])
    single = tmp_path / "single"
    copy_solution("phong", single)
    assert [e.assignment for e in locate(single, ["phong"])] == ["phong"]  # a one-assignment bundle: flat is fine
    empty = tmp_path / "empty"
    (empty / "notes").mkdir(parents=True)
    (empty / "notes" / "readme.txt").write_text("x")
    with pytest.raises(SubmissionError, match=r"no assignment folders found in your submission \(it holds notes/\)"):
        locate(empty, known)


def test_no_egl_gives_one_clear_message(tmp_path):
    copy_solution("blinn_phong", tmp_path / "blinn_phong")
    env = dict(os.environ, __EGL_VENDOR_LIBRARY_FILENAMES=str(tmp_path / "none.json"))
    env.pop("DISPLAY", None)  # with an X display the grader falls back to GLX (tests/test_backends.py)
    env.pop("GRADER_GL", None)
    p = run_cli("check", tmp_path, "--json", tmp_path / "r.json", env=env)
    assert p.returncode == 2
    assert "libegl1 libegl-mesa0 libgl1-mesa-dri" in p.stderr
    assert "Traceback" not in p.stderr + p.stdout
    doc = json.loads((tmp_path / "r.json").read_text())
    assert doc["errors"] and doc["assignments"][0]["passed"] is False


def test_python_dash_m_and_help():
    p = run_cli("--help")
    assert p.returncode == 0 and "check" in p.stdout
    p = run_cli("check", "--help")
    assert p.returncode == 0 and "--assignment" in p.stdout and "exit status" in p.stdout


def test_help_lists_the_assignments_of_the_course_in_use(tmp_path):
    """The issue: `grader check --help` under GRADER_HOME listed the built-in course's assignments."""
    other = ROOT / "examples" / "eye_space_course"  # one assignment, phong_eye
    for args, env in ((("--course", other, "check", "--help"), None), (("check", "--help", "--course", other), None),
                      (("calibrate", "--help"), dict(os.environ, GRADER_HOME=str(other)))):
        p = run_cli(*args, env=env)
        assert p.returncode == 0, p.stderr
        assert "its assignments (--assignment NAME): phong_eye" in p.stdout and str(other) in p.stdout, p.stdout
        assert not any(n in p.stdout for n in ("blinn_phong", "multi_light", "cel/")), p.stdout
    p = run_cli("check", "--help")  # no course named: the grader's own, every one of its assignments
    assert p.returncode == 0 and all(n in p.stdout for n in ASSIGNMENTS), p.stdout
    p = run_cli("--course", tmp_path / "none", "check", "--help")  # help still works, and says what is wrong
    assert p.returncode == 0 and f"course: --course {tmp_path / 'none'}: no such folder" in p.stdout
    p = run_cli("init", "--help")  # init makes a course: no course line
    assert p.returncode == 0 and "its assignments" not in p.stdout


def test_reference_images_match_a_fresh_render():
    p = run_cli("reference", "verify", timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "STALE" not in p.stdout and "DIFFERS" not in p.stdout
    assert p.stdout.count("OK ") >= 20


def test_make_demo_labels_each_run_and_its_exit_status():
    """make demo grades the reference solutions (exit 0) and examples/typical_mistakes (exit 1)."""
    import shutil
    import subprocess

    if shutil.which("make") is None:
        pytest.skip("no make on PATH")
    p = subprocess.run(["make", "-s", "demo"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    lines = [line for line in p.stdout.splitlines() if line.startswith("== demo")]
    assert lines == [
        "== demo 1 of 2: grader check reference/solutions (correct shaders: exit status 0 expected)",
        "== demo 1 of 2: exit status 0, as expected",
        "== demo 2 of 2: grader check examples/typical_mistakes (one classic mistake per assignment: "
        "exit status 1 expected)",
        "== demo 2 of 2: exit status 1, as expected (the shaders are wrong on purpose)",
    ]
    # the demo's second submission holds one compile error, shown on the student's own file and line
    assert "phong/shader.frag:" in p.stdout


def test_each_assignment_s_own_file_names_are_the_ones_looked_for(tmp_path):
    """A course whose assignments name their files differently (files:): each folder is read, and told, by
    its own assignment's names."""
    from grader.submission import SubmissionError, locate, read_sources

    names = {"phong": ("phong.vert", "phong.frag"), "cel": ("shader.vert", "shader.frag")}
    flat = tmp_path / "flat"
    flat.mkdir()
    (flat / "phong.vert").write_text("x")
    with pytest.raises(SubmissionError) as exc:
        locate(flat, list(names), files=names.__getitem__)
    assert "holds phong.vert at its top" in str(exc.value)
    assert "in a folder named after it (phong/ with phong.vert and phong.frag, cel/ with shader.vert and " \
           "shader.frag)" in str(exc.value)
    (flat / "phong.vert").unlink()
    (flat / "notes.txt").write_text("x")
    with pytest.raises(SubmissionError, match=r"expected one or more of phong/ with phong\.vert and phong\.frag, "
                                              r"cel/ with shader\.vert and shader\.frag"):
        locate(flat, list(names), files=names.__getitem__)
    tree = tmp_path / "tree"
    for folder, files in (("phong", ("phong.vert", "phong.frag")), ("cel", ("shader.vert", "shader.frag"))):
        (tree / folder).mkdir(parents=True)
        for f in files:
            (tree / folder / f).write_text(f"// {f}")
    entries = locate(tree, list(names), files=names.__getitem__)
    assert [(e.assignment, e.files) for e in entries] == [("phong", names["phong"]), ("cel", names["cel"])]
    sources = read_sources(entries[0])
    assert (sources.vertex, sources.fragment) == (b"// phong.vert", b"// phong.frag") and not sources.problems
    assert (sources.vertex_name, sources.fragment_name) == ("phong/phong.vert", "phong/phong.frag")
    elsewhere = tmp_path / "elsewhere"  # phong graded alone, its shaders only in another assignment's folder
    (elsewhere / "cel").mkdir(parents=True)
    (elsewhere / "cel" / "shader.frag").write_text("x")
    (elsewhere / "readme.txt").write_text("x")
    with pytest.raises(SubmissionError, match=r"holds shaders only in cel/ .*: upload phong's phong\.vert and "
                                              r"phong\.frag, at the top or in a folder named phong/"):
        locate(elsewhere, list(names), "phong", files=names.__getitem__)
