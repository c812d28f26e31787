"""grader calibrate: the margins from real renders, the flags, and clear errors for a bad corpus."""

from __future__ import annotations

import json

from conftest import COURSE, run_cli
from grader.corpus import Case
from grader.calibrate.margins import analyse
from grader.calibrate.scores import CaseScores, SceneScores


def _case(name, expect):
    return Case("cel", name, name, expect, None if expect == "pass" else "model", None, b"", b"", None)


def test_flags_uncaught_mistake_and_redundant_scene():
    a = COURSE.load("cel")
    s0, s1 = a.scenes[0].name, a.scenes[1].name
    cases = [_case("ok", "pass"), _case("caught", "fail"), _case("sneaky", "fail")]

    def row(ff):
        return SceneScores(ssim=1.0 - ff, failing_fraction=ff, passed=ff <= 0.01, nonfinite_pixels=0)

    results = {
        "ok": CaseScores("passed", {s.name: row(0.002) for s in a.scenes}),
        "caught": CaseScores("failed", {s.name: row(0.2 if s.name == s0 else 0.0) for s in a.scenes}),
        "sneaky": CaseScores("passed", {s.name: row(0.005) for s in a.scenes}),
    }
    r = analyse(a, cases, results)
    assert r["uncaught"] == ["sneaky"] and not r["ok"]
    by_name = {s["name"]: s for s in r["scenes"]}
    assert by_name[s0]["unique"] == ["caught"] and not by_name[s0]["redundant"]
    assert by_name[s1]["redundant"]
    assert r["margin"]["failing_fraction"]["worst_correct"] == 0.002
    assert tuple(by_name[s0]["mistake_best"]["failing_fraction"]) == (0.005, "sneaky")
    assert tuple(by_name[s0]["closest_caught"]["failing_fraction"]) == (0.2, "caught")


def test_calibrate_cel_has_a_positive_margin(tmp_path):
    out = tmp_path / "cal.json"
    p = run_cli("calibrate", "--assignment", "cel", "--json", out)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "margin, failing fraction" in p.stdout and "Traceback" not in p.stderr
    doc = json.loads(out.read_text())
    (r,) = doc["assignments"]
    ff = r["margin"]["failing_fraction"]
    assert ff["worst_correct"] <= ff["threshold"] < ff["weakest_mistake"]
    assert r["ok"] and not r["uncaught"] and not r["correct_failures"]
    assert r["text_mismatches"] == [] and len(r["text_claims"]) >= 5  # every scene text checked and true
    assert "claims checked, each backed by a mistake the scene catches" in p.stdout
    assert len(r["scenes"]) >= 5 and any(s["hidden"] for s in r["scenes"])
    # coverage (issue 15): the light behind the object and a point light closer than the radius are each
    # shown by the scene added for it, so cel has no hole (tests/test_coverage.py checks holes are found);
    # what the scenes show is named
    cov = {c["name"]: c for c in r["coverage"]["configurations"]}
    assert r["coverage"]["holes"] == [] and "HOLE" not in p.stdout
    assert cov["light_behind"]["shown_by"] == ["light_from_behind"] and not cov["light_behind"]["hole"]
    assert cov["close_light"]["shown_by"] == ["point_light_close_to_the_surface"]
    assert cov["non_uniform_scale"]["shown_by"] == ["seven_bands_scaled_torus", "hidden_moved_light"]
    assert "coarse_sphere_two_bands" in cov["coarse_mesh"]["shown_by"]
    assert set(cov["directional_light"]["shown_by"]) | set(cov["point_light"]["shown_by"]) == {
        s["name"] for s in r["scenes"]}
    assert all(v["shares"]["clipped_sum"] is not None for v in r["coverage"]["scenes"].values())


def test_bad_corpus_is_reported_with_file_and_line(tmp_path):
    case = tmp_path / "cel" / "broken"
    case.mkdir(parents=True)
    (case / "shader.vert").write_text("x")
    (case / "shader.frag").write_text("x")
    (case / "case.yaml").write_text("description: a case\nexpect: maybe\n")
    p = run_cli("calibrate", "--assignment", "cel", "--corpus", tmp_path)
    assert p.returncode == 2
    assert f"{case / 'case.yaml'}:2" in p.stderr and "Traceback" not in p.stderr
    (case / "case.yaml").write_text("description: a case\nexpect: fail\n")
    p = run_cli("calibrate", "--assignment", "cel", "--corpus", tmp_path)
    assert p.returncode == 2 and "names its family" in p.stderr
    p = run_cli("calibrate", "--assignment", "cel", "--corpus", tmp_path / "nowhere")
    assert p.returncode == 2 and "no corpus" in p.stderr
