"""What a failing render shows when no known mistake matches it (grader/appearance.py, the scene's ``shows``):
real renders through the worker, the region maps stored beside the mistake renders."""

from __future__ import annotations

import json
import shutil

from conftest import COURSE, ROOT, solution
from grader.appearance import measure
from grader.diagnosis import MistakeStore
from grader.images import read_reference_png

NO_MATCH = "No known mistake matches this render"


def _scaled_diffuse(factor: str) -> str:
    vert, frag = solution("blinn_phong")
    changed = frag.replace("max(Kd * dot(l, n) * Id, 0.0)", f"max({factor} * Kd * dot(l, n) * Id, 0.0)")
    assert changed != frag
    return changed


def test_a_dimmed_lit_area_is_told_no_mistake_matches_and_that_it_is_too_dark(grade_folder, write_submission):
    """Kd halved, a mistake the corpus does not know: no hint, the sentence before the description, and the
    lit area too dark (not a wrong hue: the ambient term, unchanged, only weighs more)."""
    vert = solution("blinn_phong")[0]
    doc = grade_folder(write_submission({"blinn_phong": (vert, _scaled_diffuse("0.5"))}), "blinn_phong")
    failed = [s for s in doc["assignments"][0]["scenes"] if not s["passed"] and not s["hidden"]]
    assert len(failed) >= 6
    for s in failed:
        assert s["hint"] is None and s["shows"] is not None, s["name"]
        reasons, rest = s["message"].split(f". {NO_MATCH}", 1)
        assert rest.index("This scene tests:") >= 0 and "Hint:" not in rest
    dark = [s for s in failed if any(x["kind"] == "too_dark" and x["region"] == "diffuse" for x in s["shows"])]
    assert len(dark) >= 6, [(s["name"], s["shows"]) for s in failed]
    assert not [x for s in failed for x in s["shows"] if x["kind"] in ("too_bright", "wrong_hue") or
                x["region"] == "ambient"], [(s["name"], s["shows"]) for s in failed]
    for s in dark:
        shown = next(x for x in s["shows"] if x["kind"] == "too_dark")
        assert 0.4 * shown["reference"] < shown["value"] < 0.85 * shown["reference"]  # halved, ambient kept
        assert "the lit area is too dark (-" in s["message"]


def test_a_hinted_scene_and_a_passing_one_carry_no_shows(grade_folder, write_submission):
    vert, frag = solution("blinn_phong")
    swapped = frag.replace("max(Kd * dot(l, n)", "max(Ks * dot(l, n)").replace("Ks * Is * pow(", "Kd * Is * pow(")
    root = write_submission({"blinn_phong": (vert, swapped)})
    doc = grade_folder(root, "blinn_phong")
    hinted = [s for s in doc["assignments"][0]["scenes"] if s["hint"]]
    assert hinted
    for s in hinted:
        assert "shows" not in s and NO_MATCH not in s["message"]
    doc = grade_folder(write_submission({"blinn_phong": (vert, frag)}, root.parent / "correct"), "blinn_phong")
    assert all(s["passed"] and "shows" not in s for s in doc["assignments"][0]["scenes"])


def test_the_reference_shows_nothing_against_itself_and_the_maps_are_current():
    store = MistakeStore(COURSE.mistakes_dir)
    for name in ("blinn_phong", "phong", "multi_light", "moving_light"):
        a = COURSE.load(name)
        for scene in a.scenes:
            for r in scene.renders:
                regions = store.regions(r)
                assert regions is not None, f"{name}/{r.label}: run grader calibrate --assignment {name} --write-mistakes"
                image, coverage = read_reference_png(COURSE.images_dir / name / f"{r.label}.png")
                assert measure(image, coverage, image, coverage, regions) == [], (name, r.label)


def test_a_stale_or_broken_map_says_nothing(tmp_path):
    a = COURSE.load("blinn_phong")
    scene = a.scenes[0]
    root = tmp_path / "mistakes"
    shutil.copytree(COURSE.mistakes_dir / "blinn_phong" / "_regions", root / "blinn_phong" / "_regions")
    manifest = json.loads((COURSE.mistakes_dir / "manifest.json").read_text())
    assert MistakeStore(COURSE.mistakes_dir).regions(scene) is not None
    manifest["regions"]["blinn_phong"][scene.label]["scene_hash"] = "0" * 64  # the scene changed since
    (root / "manifest.json").write_text(json.dumps(manifest))
    assert MistakeStore(root).regions(scene) is None
    image, coverage = read_reference_png(ROOT / "reference/images/blinn_phong" / f"{scene.name}.png")
    assert MistakeStore(root).shows(scene, image * 0.5, coverage, image, coverage) == []
    (root / "blinn_phong" / "_regions" / f"{a.scenes[1].label}.png").write_bytes(b"not a png")
    assert MistakeStore(root).regions(a.scenes[1]) is None
    for broken in ({"blinn_phong": {scene.label: "nonsense"}}, {"blinn_phong": [1]}, [2], "x"):
        (root / "manifest.json").write_text(json.dumps({"regions": broken}))
        assert MistakeStore(root).regions(scene) is None


def test_the_report_says_it_once_before_what_the_scene_tests():
    from grader.report.page import scene_block
    from grader.result import AssignmentResult, Reason, SceneResult, Shown, Status

    t = "A point light: shows v."
    scene = SceneResult("s", 2.0, (256, 256), tests=t, ssim=0.95, failing_fraction=0.024,
                        reasons=[Reason.gate(0.024, 0.01)], shows=[Shown("too_dark", "diffuse", 0.2, 0.31)])
    html = scene_block(AssignmentResult("phong", Status.FAILED, 2.0, [scene]), scene, {})
    said = "No known mistake matches this render; it shows: the lit area is too dark (-35 % luminance)."
    assert html.count(said) == 1 and html.count(t) == 1
    assert html.index("2.4 % of the object") < html.index(said) < html.index(t)
    assert "Hint:" not in html
