"""Gradescope / PrairieLearn / JUnit writers and the student view of hidden scenes, on real grades."""

from __future__ import annotations

import base64
import io
import json
import xml.etree.ElementTree as ET

import pytest

from conftest import ASSIGNMENTS, COURSE, lay_out, run_cli, solution

SUBMITTED = ("blinn_phong", "phong", "cel")
ABSENT = tuple(n for n in ASSIGNMENTS if n not in SUBMITTED)


@pytest.fixture(scope="module")
def graded(worker, tmp_path_factory):
    """blinn_phong correct, phong wrong (no re-normalisation), cel a compile error, the course's other
    assignments not submitted; images kept."""
    from grader import runner

    root = tmp_path_factory.mktemp("formats") / "sub"
    files = {"blinn_phong": solution("blinn_phong"),
             "phong": (solution("phong")[0], solution("phong")[1].replace("normalize(enorm)", "enorm")),
             "cel": (solution("cel")[0], solution("cel")[1].replace("void main", "void main("))}
    lay_out(root, files)
    g = runner.grade_folder(root, None, runner.Options(COURSE, keep_images=True), worker=worker)
    statuses = {a.name: a.status.value for a in g.result.assignments}
    assert statuses == {"blinn_phong": "passed", "phong": "failed", "cel": "compile_error",
                        **{n: "not_submitted" for n in ABSENT}}
    assert ABSENT  # the course has more assignments than the three submitted
    return root, g.result.to_json(), g.images


def typed(document: dict):
    """The writers read the typed result; the tests read the document, loaded back by the one reader."""
    from grader.result import SubmissionResult

    return SubmissionResult.from_json(document)


def _hidden(document):
    return {(a["name"], s["name"]) for a in document["assignments"] for s in a["scenes"] if s["hidden"]}


def test_gradescope_results(graded):
    from grader.formats import gradescope

    _, doc, _ = graded
    r = gradescope.results(typed(doc))
    json.dumps(r)
    assert set(r) >= {"score", "output", "visibility", "stdout_visibility", "tests"}
    visible = sum(s["points"] for a in doc["assignments"] for s in a["scenes"] if not s["hidden"])
    visible_top = sum(s["max_points"] for a in doc["assignments"] for s in a["scenes"] if not s["hidden"])
    # before release the score is the visible scenes' (Gradescope's top-level score overrides the tests'),
    # and the tests' scores add up to it: a hidden scene's test carries 0 of 0 points
    assert r["score"] == pytest.approx(visible) == pytest.approx(sum(t["score"] for t in r["tests"]))
    assert len(r["tests"]) == sum(len(a["scenes"]) for a in doc["assignments"])
    hidden = {f"{a} / {s}" for a, s in _hidden(doc)}
    assert len(hidden) >= len(ASSIGNMENTS)  # one or more per assignment
    for t in r["tests"]:
        assert set(t) >= {"name", "score", "max_score", "status", "output", "visibility"}
        assert t["status"] in ("passed", "failed") and 0 <= t["score"] <= t["max_score"]
        if t["name"] in hidden:  # never shown to students, and no points (Gradescope's rule for "hidden")
            assert t["visibility"] == "hidden" and t["score"] == t["max_score"] == 0
            assert t["output"].startswith("hidden scene, staff only: ")  # its real result, for staff
        else:
            assert t["visibility"] == "visible"
    compile_test = next(t for t in r["tests"] if t["name"].startswith("cel /"))
    assert compile_test["status"] == "failed" and "cel/shader.frag:" in compile_test["output"]
    # the top-level output is the student view: no hidden scene's values or message
    phong_hidden = next(s for a in doc["assignments"] if a["name"] == "phong" for s in a["scenes"] if s["hidden"])
    assert phong_hidden["message"] not in r["output"]
    # ... and no total: the visible points, and when the hidden scenes are graded
    assert f"total {visible:g}/{visible_top:g} points on the visible scenes" in r["output"]
    assert "hidden scenes are graded after the deadline" in r["output"]
    assert f"/{sum(a['max_score'] for a in doc['assignments']):g} points" not in r["output"]
    missing = [t for t in r["tests"] if t["name"].split(" /")[0] in ABSENT]
    absent_scenes = sum(len(a["scenes"]) for a in doc["assignments"] if a["name"] in ABSENT)
    assert len(missing) == absent_scenes and all(t["score"] == 0 and "not submitted" in t["output"] for t in missing)
    released = gradescope.results(typed(doc), released=True)  # after the instructor's release: every scene
    assert released["score"] == pytest.approx(sum(a["score"] for a in doc["assignments"]))
    assert all(t["visibility"] == "visible" for t in released["tests"])
    assert sum(t["max_score"] for t in released["tests"]) == sum(a["max_score"] for a in doc["assignments"])
    assert "hidden scenes are graded after the deadline" not in released["output"]


# phong's reference solution, except under the light of its hidden scene (hidden_second_light_position), where
# it draws black: tuned to the visible scenes. Every visible scene passes; the hidden one fails.
HIDDEN_PHONG_LIGHT = "vec4(-0.5, -1.5, 2.5, 1.0)"


def tuned_to_the_visible_scenes() -> tuple[str, str]:
    vert, frag = solution("phong")
    (hidden,) = [s for s in COURSE.load("phong").scenes if s.hidden]
    assert [tuple(light.position) for light in hidden.lights] == [(-0.5, -1.5, 2.5, 1.0)]  # HIDDEN_PHONG_LIGHT
    tuned = frag.replace("void main()\n{", "void main()\n{\n    if (light_position == " + HIDDEN_PHONG_LIGHT +
                         ") { fragColor = vec4(0.0, 0.0, 0.0, 1.0); return; }", 1)
    assert tuned != frag
    return vert, tuned


@pytest.fixture(scope="module")
def tuned(worker, tmp_path_factory):
    from grader import runner

    root = lay_out(tmp_path_factory.mktemp("tuned") / "sub", {"phong": tuned_to_the_visible_scenes()})
    g = runner.grade_folder(root, "phong", runner.Options(COURSE, keep_images=True), worker=worker)
    (a,) = g.result.assignments
    assert [s.passed for s in a.scenes if not s.hidden] == [True] * sum(not s.hidden for s in a.scenes)
    assert [s.passed for s in a.scenes if s.hidden] == [False]
    return g.result, g.images


def test_a_submission_tuned_to_the_visible_scenes_scores_full_marks_until_release(tuned):
    """PrairieLearn shows its score at once and Gradescope may show the total: before the release neither, nor
    any text or test a student sees, gives the hidden scene's failure away; after it, its point is lost."""
    from grader.formats import gradescope, prairielearn

    result, images = tuned
    phong = COURSE.load("phong")
    top = phong.max_score
    visible_top = sum(s.points for s in phong.scenes if not s.hidden)
    assert visible_top < top  # 11 of 12: the hidden scene's point

    pl = prairielearn.results(result, images)
    assert pl["gradable"] and pl["score"] == 1.0
    assert pl["message"] == f"visible scenes: {visible_top:g}/{visible_top:g} points; hidden scenes are graded after the deadline"
    assert all(t["points"] == t["max_points"] for t in pl["tests"]) and not any("hidden" in t["name"] for t in pl["tests"])
    text = json.dumps(pl)
    assert "hidden_second_light_position" in pl["output"]  # by name only ...
    assert f"/{top:g}" not in text and "FAIL" not in pl["output"]  # ... no total, no failure

    gs = gradescope.results(result)
    seen = [t for t in gs["tests"] if t["visibility"] != "hidden"]  # what a student can ever see
    assert gs["score"] == visible_top and sum(t["max_score"] for t in seen) == visible_top
    assert all(t["status"] == "passed" and t["score"] == t["max_score"] for t in seen)
    assert f"total {visible_top:g}/{visible_top:g} points on the visible scenes" in gs["output"]
    assert f"/{top:g}" not in gs["output"] and "FAIL" not in gs["output"]
    (staff,) = [t for t in gs["tests"] if t["visibility"] == "hidden"]
    assert staff["status"] == "failed" and staff["output"].startswith(f"hidden scene, staff only: 0/1 points, failed")

    pl_after = prairielearn.results(result, images, released=True)
    assert pl_after["score"] == pytest.approx(visible_top / top)  # 11/12 = 0.9167
    assert pl_after["message"].startswith(f"all scenes: {visible_top:g}/{top:g} points")
    assert [t["status"] for t in pl_after["tests"] if "hidden_" in t["name"]] == ["failed"]
    gs_after = gradescope.results(result, released=True)
    assert gs_after["score"] == visible_top and sum(t["max_score"] for t in gs_after["tests"]) == top
    assert [t["visibility"] for t in gs_after["tests"]] == ["visible"] * len(phong.scenes)
    assert f"total {visible_top:g}/{top:g} points" in gs_after["output"]


def test_prairielearn_results(graded):
    from grader.formats import prairielearn
    from PIL import Image

    _, doc, images = graded
    r = prairielearn.results(typed(doc), images)
    text = json.dumps(r)
    assert len(text) <= 1_000_000
    assert r["gradable"] is True
    visible = [s for a in doc["assignments"] for s in a["scenes"] if not s["hidden"]]
    # PrairieLearn shows the score at once: the visible scenes' until the release
    assert r["score"] == pytest.approx(sum(s["points"] for s in visible) / sum(s["max_points"] for s in visible))
    released = prairielearn.results(typed(doc), images, released=True)
    total = sum(a["max_score"] for a in doc["assignments"])
    assert released["score"] == pytest.approx(sum(a["score"] for a in doc["assignments"]) / total)
    assert len(released["tests"]) == sum(len(a["scenes"]) for a in doc["assignments"])
    hidden = {f"{a} / {s}" for a, s in _hidden(doc)}
    with_images = 0
    assert not hidden & {t["name"] for t in r["tests"]}  # no per-test visibility: hidden scenes left out
    assert len(r["tests"]) == sum(not s["hidden"] for a in doc["assignments"] for s in a["scenes"])
    assert "hidden scenes are graded after the deadline" in r["message"] and r["message"].startswith("visible scenes:")
    absent = [t for t in r["tests"] if t["name"].split(" /")[0] in ABSENT]
    assert absent and all(t["message"] == "not submitted" for t in absent)
    for t in r["tests"]:
        assert set(t) >= {"name", "description", "points", "max_points", "message", "output", "images"}
        for picture in t["images"]:
            head, data = picture["url"].split(",", 1)
            assert head == "data:image/png;base64"
            with Image.open(io.BytesIO(base64.b64decode(data))) as im:
                assert im.size == (256, 256)
            with_images += 1
    assert with_images >= 3  # phong's failing visible scenes show render, reference and failing pixels


def test_prairielearn_is_not_gradable_when_nothing_compiled(graded):
    from grader.formats import prairielearn

    _, doc, _ = graded
    only_cel = dict(doc, assignments=[a for a in doc["assignments"] if a["name"] == "cel"])
    r = prairielearn.results(typed(only_cel))
    assert r["gradable"] is False and r["score"] == 0.0
    assert r["tests"][0]["status"] == "compile_error"


def test_junit_xml(graded):
    from grader.formats import junit

    _, doc, _ = graded
    root = junit.tree(typed(doc))
    ET.fromstring(ET.tostring(root))  # well-formed
    suites = {s.get("name"): s for s in root.findall("testsuite")}
    assert set(suites) == set(ASSIGNMENTS)
    for name in ABSENT:
        assert suites[name].get("failures") == str(len(suites[name].findall("testcase")))
        assert {f.get("type") for f in suites[name].iter("failure")} == {"not_submitted"}
    assert suites["blinn_phong"].get("failures") == "0" and suites["blinn_phong"].get("errors") == "0"
    assert int(suites["phong"].get("failures")) >= 1
    assert suites["cel"].get("errors") == str(len(suites["cel"].findall("testcase")))
    error = suites["cel"].find("testcase/error")
    assert error.get("type") == "compile_error" and "cel/shader.frag:" in error.text
    assert int(root.get("tests")) == sum(len(a["scenes"]) for a in doc["assignments"])


def test_student_view_keeps_only_the_name_of_hidden_scenes_and_no_total(graded):
    from grader.formats import HIDDEN_PENDING, student_view

    _, doc, _ = graded
    view = student_view(typed(doc)).to_json()
    for a, b in zip(doc["assignments"], view["assignments"]):
        for s, t in zip(a["scenes"], b["scenes"]):
            if s["hidden"]:
                assert (t["name"], t["max_points"]) == (s["name"], s["max_points"])
                assert t["passed"] is None and t["points"] is None and t["ssim"] is None and t["tests"] is None
                assert t["message"] == HIDDEN_PENDING
            else:
                assert t == s
        visible = [s for s in a["scenes"] if not s["hidden"]]
        assert b["score"] == sum(s["points"] for s in visible) and b["max_score"] == sum(s["max_points"] for s in visible)
        assert b["hidden_scenes"] == 1
    assert doc["assignments"][0]["scenes"][-1]["ssim"] is not None  # the original is untouched


def test_check_writes_every_platform_file_even_when_nothing_can_be_graded(tmp_path):
    gs, pl, ju = tmp_path / "gs.json", tmp_path / "pl.json", tmp_path / "junit.xml"
    result = run_cli("check", tmp_path / "no-such-folder", "--gradescope", gs, "--prairielearn", pl, "--junit", ju)
    assert result.returncode == 2
    g = json.loads(gs.read_text())
    assert g["score"] == 0 and "no such folder" in g["output"] and g["tests"] == []
    p = json.loads(pl.read_text())
    assert p["gradable"] is False and "no such folder" in p["output"]
    error = ET.parse(ju).getroot().find("testsuite/testcase/error")
    assert "no such folder" in error.get("message")


def test_check_views_student_and_instructor(graded, tmp_path):
    root, _, _ = graded
    student = run_cli("check", root, "--assignment", "blinn_phong", "--view", "student", "--json", "-",
                      "--junit", tmp_path / "j.xml", "--gradescope", tmp_path / "g.json")
    doc = json.loads(student.stdout)
    hidden = [s for s in doc["assignments"][0]["scenes"] if s["hidden"]]
    assert hidden and all(s["ssim"] is None and s["passed"] is None for s in hidden)
    assert all(s["message"] == "hidden scene: graded after the deadline" for s in hidden)
    assert doc["view"] == "student"
    g = json.loads((tmp_path / "g.json").read_text())  # Gradescope keeps the details, for staff until the release
    hidden_test = next(t for t in g["tests"] if t["visibility"] == "hidden")
    assert "SSIM" in hidden_test["output"] and hidden_test["max_score"] == 0
    released = run_cli("check", root, "--assignment", "blinn_phong", "--view", "student", "--release-hidden",
                       "--json", "-", "--gradescope", tmp_path / "g2.json")
    doc = json.loads(released.stdout)  # released: the student view shows the hidden scenes in full
    assert doc["view"] == "student" and all(s["ssim"] is not None for s in doc["assignments"][0]["scenes"])
    g = json.loads((tmp_path / "g2.json").read_text())
    assert all(t["visibility"] == "visible" for t in g["tests"]) and g["score"] == doc["assignments"][0]["score"]
    instructor = run_cli("check", root, "--assignment", "blinn_phong", "--view", "instructor", "--json", "-")
    doc = json.loads(instructor.stdout)
    assert all(s["ssim"] is not None for s in doc["assignments"][0]["scenes"])


def test_prairielearn_stays_under_one_megabyte_with_incompressible_images():
    import numpy as np

    from grader.formats import prairielearn
    from grader.grading import SceneImages

    rng = np.random.default_rng(0)
    scenes, images = [], {}
    for i in range(12):  # noise does not compress: ~260 KB of PNG per image, 3 images per scene
        name = f"s{i}"
        scenes.append({"name": name, "passed": False, "ssim": 0.5, "points": 0.0, "max_points": 1.0,
                       "resolution": [256, 256], "message": "x" * 5000, "failing_fraction": 0.5,
                       "nonfinite_pixels": 0, "tests": "t", "hidden": False})
        noise = rng.random((256, 256, 3), dtype=np.float32)
        mask = rng.random((256, 256)) > 0.5
        images[name] = SceneImages(noise, noise[::-1].copy(), mask, mask, mask, np.zeros_like(mask))
    doc = {"assignments": [{"name": "phong", "status": "failed", "passed": False, "score": 0.0, "max_score": 12.0,
                            "errors": [], "warnings": [], "scenes": scenes}]}
    r = prairielearn.results(typed(doc), {"phong": images})
    assert len(json.dumps(r)) <= prairielearn.MAX_RESULTS_BYTES
    shown = sum(1 for t in r["tests"] if t["images"])
    assert 0 < shown < 12 and f"images of {12 - shown} scene(s) left out" in r["message"]
