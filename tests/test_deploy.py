"""One list of system packages (grader/deploy/system-packages.txt) behind README, setup.sh, the Dockerfile and
the clean-machine test; the export writes the PrairieLearn image and questions; the PrairieLearn
entrypoint grades a fake /grade tree (Docker does not run on this machine: the image itself is built by
`make clean-machine-test`'s chroot, which runs the Dockerfile's one RUN line)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import COURSE, ROOT, run_cli, solution

from grader.export.command import system_packages

VISIBLE_PHONG = sum(not s.hidden for s in COURSE.load("phong").scenes)  # the tests a student sees


def test_one_list_of_system_packages():
    packages = system_packages()
    assert "libgl1" in packages  # glcontext's EGL backend loads libGL.so.1 (a minbase Debian lacks it)
    readme = (ROOT / "README.md").read_text()
    lines = re.findall(r"apt-get install ([a-z0-9 .+-]+)", readme)
    assert lines and all(line.split() == packages for line in lines), lines
    setup = (ROOT / "grader" / "deploy" / "setup.sh").read_text()
    assert "system-packages.txt" in setup and "apt-get install" in setup
    assert setup.rstrip().endswith("-m grader reference verify")
    assert "setup.sh" in (ROOT / "grader" / "deploy" / "Dockerfile").read_text()
    assert "export gradescope" in (ROOT / "scripts" / "clean_machine_test.sh").read_text()


@pytest.fixture(scope="module")
def prairielearn(tmp_path_factory):
    out = tmp_path_factory.mktemp("pl") / "pl"
    result = run_cli("export", "prairielearn", "--out", out)
    assert result.returncode == 0, result.stderr
    return out


def test_prairielearn_export_has_an_image_an_entrypoint_and_questions(prairielearn):
    image = prairielearn / "image"
    for name in ("Dockerfile", "setup.sh", "system-packages.txt", "requirements.txt", "run_prairielearn"):
        assert (image / name).is_file(), name
    assert os.access(image / "run_prairielearn", os.X_OK) and os.access(image / "setup.sh", os.X_OK)
    assert (image / "reference" / "solutions" / "cel" / "shader.frag").is_file()  # reference verify renders them
    info = json.loads((prairielearn / "questions" / "cel" / "info.json").read_text())
    options = info["externalGradingOptions"]
    assert options["enabled"] and options["entrypoint"] == "/grader/run_prairielearn" and options["timeout"] >= 60
    assert info["gradingMethod"] == "External" and options["image"]
    assert (prairielearn / "questions" / "cel" / "tests" / "assignment").read_text().strip() == "cel"
    assert 'file-names="shader.vert, shader.frag"' in (prairielearn / "questions" / "cel" / "question.html").read_text()
    again = json.loads((prairielearn / "questions" / "cel" / "info.json").read_text())["uuid"]
    assert again == info["uuid"]


def run_entrypoint(image: Path, grade: Path, python: str = sys.executable) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("GRADER_HOME", "GRADER_VIEW", "PYTHONPATH")}
    env.update(PL_GRADE=str(grade), GRADER_PYTHON=python)
    proc = subprocess.run([str(image / "run_prairielearn")], env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return json.loads((grade / "results" / "results.json").read_text())


def fake_grade(root: Path, assignment: str, vert: str, frag: str) -> Path:
    (root / "student").mkdir(parents=True)
    (root / "tests").mkdir()
    (root / "tests" / "assignment").write_text(assignment + "\n")
    (root / "student" / "shader.vert").write_text(vert)
    (root / "student" / "shader.frag").write_text(frag)
    return root


def test_the_prairielearn_entrypoint_grades_a_fake_grade_tree(prairielearn, tmp_path):
    image = prairielearn / "image"
    vert, frag = solution("phong")
    right = run_entrypoint(image, fake_grade(tmp_path / "ok", "phong", vert, frag))
    assert right["gradable"] and right["score"] == 1.0
    assert "hidden scenes are graded after the deadline" in right["message"]
    assert not any("hidden" in t["name"] for t in right["tests"]) and len(right["tests"]) == VISIBLE_PHONG
    wrong = run_entrypoint(image, fake_grade(tmp_path / "bad", "phong", vert, frag.replace("normalize(enorm)", "enorm")))
    assert wrong["gradable"] and 0 < wrong["score"] < 1.0
    assert any(t["images"] for t in wrong["tests"])  # the failing scenes show the renders


def test_an_infrastructure_failure_is_not_gradable_and_shows_no_details(prairielearn, tmp_path):
    image = prairielearn / "image"
    vert, frag = solution("phong")
    broken = run_entrypoint(image, fake_grade(tmp_path / "g", "phong", vert, frag), python="/bin/false")
    assert broken["gradable"] is False and "not in your submission" in broken["message"]
    sub = tmp_path / "sub"
    (sub / "phong").mkdir(parents=True)
    (sub / "phong" / "shader.vert").write_text(vert)
    (sub / "phong" / "shader.frag").write_text(frag)
    env = dict(os.environ, GRADER_EGL_DEVICE="99")  # no such EGL device: no OpenGL context
    result = run_cli("check", sub, "--gradescope", tmp_path / "gs.json", "--prairielearn", tmp_path / "pl.json",
                     env=env)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    pl = json.loads((tmp_path / "pl.json").read_text())
    assert pl["gradable"] is False and "apt-get" not in json.dumps(pl)
    gs = json.loads((tmp_path / "gs.json").read_text())
    assert "apt-get" not in gs["output"] and "autograder failed" in gs["output"] and gs["score"] == 0
    staff = [t for t in gs["tests"] if t["visibility"] == "hidden"]
    assert len(gs["tests"]) == 1 and "apt-get install" in staff[0]["output"]  # the details, for staff only


def test_the_platform_entrypoints_grade_each_assignment_in_a_fresh_worker(tmp_path):
    """Memory then peaks at one assignment's, not the sum (docs/batch-grading.md, Gradescope settings)."""
    from grader import runner
    from grader.sandbox import Worker

    for script in ("run_autograder", "run_prairielearn"):
        assert "--worker-per-assignment" in (ROOT / "grader" / "deploy" / script).read_text()
    sub = tmp_path / "sub"
    for name in ("blinn_phong", "phong"):
        (sub / name).mkdir(parents=True)
        vert, frag = solution(name)
        (sub / name / "shader.vert").write_text(vert)
        (sub / name / "shader.frag").write_text(frag)
    worker, pids = Worker(), []
    start = worker.start

    def counted_start():
        start()
        pids.append(worker.pid)

    worker.start = counted_start
    try:
        options = runner.Options(COURSE, worker_per_assignment=True)
        doc = runner.grade_folder(sub, None, options, worker=worker).result.to_json()
    finally:
        worker.close()
    graded = [a for a in doc["assignments"] if a["status"] != "not_submitted"]
    assert [a["status"] for a in graded] == ["passed", "passed"]
    assert len(pids) == 2 and pids[0] != pids[1]
