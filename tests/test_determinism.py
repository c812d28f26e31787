"""Determinism: the same submission gives the same document, run after run and thread count.

The submission holds every reference solution plus a wrong shader (so failing scores and
partial credit are covered too). It is graded twice by the session worker and once by a
fresh worker started with LP_NUM_THREADS=1 (llvmpipe's rasteriser threads); apart from the
timing fields (``timings``, ``seconds``) the documents, and the rendered images, must be
identical.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from conftest import ASSIGNMENTS, COURSE, ROOT, copy_solution, linked_course
from grader import runner
from grader.sandbox import Worker
from grader.stress.command import stress_folder

TIMING_FIELDS = {"timings", "seconds"}


def strip_timings(value):
    if isinstance(value, dict):
        return {k: strip_timings(v) for k, v in value.items() if k not in TIMING_FIELDS}
    if isinstance(value, list):
        return [strip_timings(v) for v in value]
    return value


@pytest.fixture(scope="module")
def submission(tmp_path_factory):
    root = tmp_path_factory.mktemp("determinism")
    for name in ASSIGNMENTS:
        copy_solution(name, root / name)
    # the phong assignment gets the lecture's Blinn-Phong shader: a wrong answer, graded the same way each time
    shutil.copy(ROOT / "tests" / "data" / "lecture_shader" / "shader.frag", root / "phong" / "shader.frag")
    shutil.copy(ROOT / "tests" / "data" / "lecture_shader" / "shader.vert", root / "phong" / "shader.vert")
    return root


def _grade(worker, path):
    return runner.grade_folder(path, None, runner.Options(COURSE, keep_images=True), worker=worker)


def _same_images(a, b):
    assert a.keys() == b.keys()
    for assignment in a:
        assert a[assignment].keys() == b[assignment].keys()
        for scene in a[assignment]:
            x, y = a[assignment][scene], b[assignment][scene]
            assert np.array_equal(x.image, y.image), (assignment, scene)
            assert np.array_equal(x.coverage, y.coverage), (assignment, scene)


def test_graded_twice_and_with_one_thread(worker, submission, monkeypatch):
    first = _grade(worker, submission)
    second = _grade(worker, submission)
    doc = first.result.to_json()
    assert [a["name"] for a in doc["assignments"]] == list(ASSIGNMENTS)
    statuses = {a["name"]: a["status"] for a in doc["assignments"]}
    assert statuses["phong"] == "failed" and statuses["blinn_phong"] == "passed"
    assert "timings" in doc["assignments"][0] and "seconds" in doc["assignments"][0]
    assert strip_timings(second.result.to_json()) == strip_timings(doc)
    _same_images(first.images, second.images)

    monkeypatch.setenv("LP_NUM_THREADS", "1")
    with Worker() as single:
        single.start()
        environ = f"/proc/{single.pid}/environ"
        if __import__("os").path.exists(environ):
            with open(environ, "rb") as f:
                assert b"LP_NUM_THREADS=1" in f.read().split(b"\0")
        one_thread = _grade(single, submission)
    assert strip_timings(one_thread.result.to_json()) == strip_timings(doc)
    _same_images(first.images, one_thread.images)


def test_stress_findings_are_deterministic(worker):
    lecture = ROOT / "tests" / "data" / "lecture_shader"
    a = stress_folder(lecture, "blinn_phong", COURSE, worker=worker)
    b = stress_folder(lecture, "blinn_phong", COURSE, worker=worker)
    assert a["findings"] and strip_timings(a) == strip_timings(b)


def test_stale_references_are_noted_every_time(worker, submission, tmp_path):
    """With no stored references every scene is rendered from the solution: each scene says so, and
    the note must not depend on whether this worker rendered them already (it once did)."""
    options = runner.Options(linked_course(tmp_path / "no-images", images=False), keep_images=True)
    first = runner.grade_folder(submission, "blinn_phong", options, worker=worker).result.to_json()
    second = runner.grade_folder(submission, "blinn_phong", options, worker=worker).result.to_json()
    scenes = first["assignments"][0]["scenes"]
    assert scenes and all(s["stale_reference"] is True for s in scenes)
    assert all("reference image is out of date" in s["message"] for s in scenes)
    assert first["assignments"][0]["passed"] and not first["assignments"][0]["warnings"]
    assert strip_timings(second) == strip_timings(first)
