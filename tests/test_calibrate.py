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


def _report(rows: dict, cases):
    """analyse() of cel with ``rows[case][scene index]`` = failing fraction (every other scene 0)."""
    a = COURSE.load("cel")

    def row(ff):
        return SceneScores(ssim=1.0 - ff, failing_fraction=ff, passed=ff <= 0.01, nonfinite_pixels=0)

    results = {c.name: CaseScores("failed" if not c.correct else "passed",
                                  {s.name: row(rows.get(c.name, {}).get(i, 0.0)) for i, s in enumerate(a.scenes)})
               for c in cases}
    return a, analyse(a, cases, results)


def _printed(r) -> str:
    import io

    from grader.calibrate.command import print_report

    buf = io.StringIO()
    print_report(dict(r, text_claims=[], text_mismatches=[]), buf)
    return buf.getvalue()


def test_the_margin_line_says_what_was_measured():
    """A correct variant past the limit is printed with '>' (the issue's "16.55% <= limit 1.00%" was false)."""
    cases = [_case("ok_fine", "pass"), _case("ok_broken", "pass"), _case("caught", "fail")]
    a, r = _report({"ok_broken": {2: 0.1655}, "caught": {0: 0.2}}, cases)
    text = _printed(r)
    assert "<= limit" not in text
    assert f"worst correct 16.55% (ok_broken in {a.scenes[2].name}) > limit  1.00%: a correct variant fails" in text
    assert "limit  1.00% < weakest mistake at its strongest scene 20.00%" in text
    _, r = _report({"caught": {0: 0.2}}, cases)
    assert "worst correct  0.00%" in _printed(r) and "<= limit  1.00%" in _printed(r)


def test_redundancy_is_said_truly_when_every_mistake_is_caught_twice():
    """Two scenes catching the same mistake: neither is needed alone, but not both can go: no REDUNDANT."""
    cases = [_case("ok", "pass"), _case("m1", "fail"), _case("m2", "fail")]
    a, r = _report({"m1": {0: 0.2, 1: 0.3}, "m2": {0: 0.2, 1: 0.1}}, cases)
    names = [s.name for s in a.scenes]
    text = _printed(r)
    assert "no scene alone catches a mistake" in text
    assert r["cover"] == [names[0]]
    assert f"a smallest set of scenes found that catches every caught mistake: 1 of {len(names)} ({names[0]})" in text
    # the scenes that catch nothing at all are the only REDUNDANT ones
    line = next(x for x in text.splitlines() if "REDUNDANT" in x)
    assert names[0] not in line and names[1] not in line and names[2] in line
    _, r = _report({"m1": {0: 0.2}, "m2": {0: 0.2, 1: 0.1}}, cases)
    assert f"scenes that alone catch a mistake: {names[0]} (m1)" in _printed(r)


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
