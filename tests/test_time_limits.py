"""Scene time limits follow from the reference solution's own cost (grader/pacing.py), so a slow shader's
score does not depend on the machine's load; a timeout costs only the scene that did not finish.

The shader is correct but slow: a loop on a uniform (shininess) costs ~30x the reference in one scene and
runs away (llvmpipe's 65,535 iterations, ~1000x) in another. It is graded five times alone and five times
beside a CPU hog (one spinning process per core), and must get the same score every time.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from conftest import ROOT, linked_course, solution

from grader.pacing import FACTOR, FLOOR_S, scene_limit

SCENES = ["rotated_camera", "coarse_sphere_point_light", "trefoil_point_light"]  # slow, runaway, slow


def slow_shader() -> str:
    """Correct output; the loop's result is scaled far below one 8-bit step, but the compiler must run it."""
    _, frag = solution("blinn_phong")
    loop = ("    float acc = 0.0;\n"
            "    int steps = shininess < 15.0 ? 65535 : int(shininess) * 15;  // 12: runaway; 32: ~25x slower\n"
            "    for (int i = 0; i < steps; i++) acc += sin(acc + float(i));\n")
    frag = frag.replace("void main()\n{\n", "void main()\n{\n" + loop)
    return frag.replace("fragColor = vec4((ambient + diffuse + specular).rgb, 1.0);",
                        "fragColor = vec4((ambient + diffuse + specular).rgb + acc * 1e-30, 1.0);")


@pytest.fixture(scope="module")
def three_scenes(tmp_path_factory):
    """blinn_phong cut to three scenes (their stored references still match: the scenes are unchanged)."""
    root = tmp_path_factory.mktemp("limits")
    assignments = root / "assignments"
    shutil.copytree(ROOT / "assignments" / "models", assignments / "models")
    data = yaml.safe_load((ROOT / "assignments" / "blinn_phong.yaml").read_text())
    by_name = {s["name"]: s for s in data["scenes"]}
    data["scenes"] = [by_name[n] for n in SCENES]
    (assignments / "blinn_phong.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    sub = root / "submission" / "blinn_phong"
    sub.mkdir(parents=True)
    vert, _ = solution("blinn_phong")
    (sub / "shader.vert").write_text(vert)
    (sub / "shader.frag").write_text(slow_shader())
    return assignments, sub.parent


def test_the_limit_is_a_multiple_of_the_reference_with_a_floor():
    assert scene_limit(0.001) == FLOOR_S
    assert scene_limit(0.02) == pytest.approx(FACTOR * 0.02)
    assert scene_limit(0.02, floor=0.1, factor=10) == pytest.approx(0.2)
    assert scene_limit(None) >= FLOOR_S  # nothing to measure (a student bundle): a fixed limit


def grade(worker, assignments: Path, submission: Path) -> dict:
    from grader import runner

    options = runner.Options(linked_course(assignments.parent))
    return runner.grade_folder(submission, "blinn_phong", options, worker=worker).result.to_json()["assignments"][0]


def hog(cores: int) -> list[subprocess.Popen]:
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(cores)]


@pytest.fixture(scope="module")
def runs(worker, three_scenes):
    """Five gradings alone, then five beside one spinning process per core (about 2.5 s and 5 s each here)."""
    assignments, submission = three_scenes
    docs = [grade(worker, assignments, submission) for _ in range(5)]
    hogs = hog(len(os.sched_getaffinity(0)))
    try:
        docs += [grade(worker, assignments, submission) for _ in range(5)]
    finally:
        for p in hogs:
            p.kill()
            p.wait()
    return docs


def test_a_slow_shader_scores_the_same_alone_and_beside_a_cpu_hog(runs):
    for doc in runs:
        scenes = {s["name"]: s for s in doc["scenes"]}
        # the slow scenes pass (their limit is 100x the reference's time on this machine, now) ...
        assert scenes["rotated_camera"]["passed"] and scenes["trefoil_point_light"]["passed"], doc["errors"]
        # ... the runaway one times out alone, after a retry, and costs only its own points
        runaway = scenes["coarse_sphere_point_light"]
        assert runaway["timed_out"] and runaway["points"] == 0 and "(tried twice)" in runaway["message"]
        assert runaway["time_limit_s"] == pytest.approx(scene_limit(runaway["reference_seconds"]), rel=1e-3)
        assert doc["status"] == "timed_out"
        assert sum("did not finish" in e for e in doc["errors"]) == 1  # said once
    scores = [doc["score"] for doc in runs]
    assert scores == [scores[0]] * 10 and scores[0] == 3  # 2 + 1 of 5 points, every time


def test_a_scene_slower_than_the_floor_passes_on_its_measured_limit(worker, three_scenes):
    """The rotated scene takes more than a tiny floor: only a limit measured from the reference lets it
    pass, and one measured in this worker does (a fixed limit at the floor would fail it)."""
    from grader import runner

    assignments, submission = three_scenes
    options = runner.Options(linked_course(assignments.parent), scene_floor_s=0.01)
    doc = runner.grade_folder(submission, "blinn_phong", options, worker=worker).result.to_json()["assignments"][0]
    scenes = {s["name"]: s for s in doc["scenes"]}
    assert scenes["rotated_camera"]["passed"] and scenes["trefoil_point_light"]["passed"]
    assert scenes["coarse_sphere_point_light"]["timed_out"]
    assert doc["timings"]["render"] > 0.01  # the slow scene did take longer than the floor


def test_a_timeout_is_said_once_in_every_output(runs):
    from grader.formats import gradescope, junit, prairielearn
    from grader.terminal import print_table
    import io

    from grader.result import SubmissionResult

    doc = {"grader_version": "x", "renderer": "r", "assignments": [runs[0]]}
    result = SubmissionResult.from_json(doc)  # the writers read the typed result, loaded back by the one reader
    assert result.to_json()["assignments"] == doc["assignments"]  # a lossless round trip
    buf = io.StringIO()
    print_table(result, buf)
    assert buf.getvalue().count("did not finish") == 1
    gs = gradescope.results(result)
    outputs = [t["output"] for t in gs["tests"]]
    assert sum("did not finish" in o for o in outputs) == 1  # the scene's own test, not every scene's
    assert [t["status"] for t in gs["tests"]] == ["passed", "failed", "passed"]
    pl = prairielearn.results(result)
    assert [t["status"] for t in pl["tests"]] == ["passed", "timed_out", "passed"] and pl["gradable"]
    xml = junit.tree(result)
    assert len(xml.findall(".//error")) == 1 and len(xml.findall(".//failure")) == 0
    json.dumps(doc)  # the document stays plain data


def test_a_scene_scored_while_the_next_one_renders_does_not_end_that_ones_limit():
    """grader.grading hands a scene's first render to the driver before it compares the previous scene:
    the previous scene's result arrives after the next one's limit event, and a timeout then is the
    next scene's (grader.pacing.Attempts.take)."""
    from types import SimpleNamespace

    from grader.pacing import Attempts

    events = [{"scene": "a", "limit_s": 0.5}, {"scene": "b", "limit_s": 0.5}, {"scene": "a", "result": "A"}]
    attempts = Attempts()
    assert attempts.take(SimpleNamespace(seconds=1.0, events=events)) == "b"
    assert attempts.done == {"a": "A"}
    events.append({"scene": "b", "result": "B"})
    assert Attempts().take(SimpleNamespace(seconds=1.0, events=events)) is None
