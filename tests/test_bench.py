"""`grader bench`: the files, their columns, the Pareto front, slopes and bad input (behaviour, not timings)."""

from __future__ import annotations

import csv
import shutil
import math
import os
from pathlib import Path

import pytest

from conftest import COURSE, ROOT, run_cli
from grader.bench.command import Case, load_cases, loglog_slope, pick
from grader.bench.report import pareto

SOLUTION = ROOT / "reference" / "solutions" / "blinn_phong"


def _corpus(root: Path) -> Path:
    """A tiny corpus: the solution (expect pass), a mistake (no specular term), an unreadable case."""
    vert = (SOLUTION / "shader.vert").read_text()
    frag = (SOLUTION / "shader.frag").read_text()
    cases = {"ok_solution": ("pass", frag)}
    wrong = frag.replace("vec4 specular = Ks", "vec4 specular = 0.0 * Ks", 1)
    assert wrong != frag
    cases["no_specular"] = ("fail", wrong)
    for name, (expect, f) in cases.items():
        d = root / "blinn_phong" / name
        d.mkdir(parents=True)
        family = "family: model\n" if expect == "fail" else ""  # grader/corpus.py's format
        (d / "case.yaml").write_text(f"description: test case\nexpect: {expect}\n{family}")
        (d / "shader.vert").write_text(vert)
        (d / "shader.frag").write_text(f)
    broken = root / "blinn_phong" / "broken"
    broken.mkdir()
    (broken / "case.yaml").write_text("expect: [unclosed\n")
    return root


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    base = tmp_path_factory.mktemp("bench")
    corpus = _corpus(base / "corpus")
    # a temporary folder of its own: another run's bench on the same machine (a shared /tmp) is not a leak
    tmp = base / "tmp"
    tmp.mkdir()
    env = dict(os.environ, TMPDIR=str(tmp))
    proc = run_cli("bench", "--smoke", "--out", base / "out", "--corpus", corpus, timeout=120, env=env)
    return proc, base / "out", set(tmp.glob("grader-bench-*"))


def test_smoke_writes_the_three_files(smoke):
    proc, out, leaked = smoke
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr
    assert (out / "bench.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out / "bench.png").stat().st_size > 10_000
    text = (out / "summary.md").read_text()
    assert "## Targets" in text and "Pareto" in text and "NVIDIA figures: not yet measured" in text
    assert not leaked  # the work folder (students for the --jobs curve, caches) is removed


def test_bench_csv_columns_and_values(smoke):
    _, out, _ = smoke
    with open(out / "bench.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    rows = [r for r in rows if not r["config"].startswith("watch_")]
    assert len(rows) >= 3
    for col in ("config", "time_per_scene_s", "error", "compile_s", "first_draw_s", "render_s", "readback_s",
                "compare_s", "ssim_error", "pareto"):
        assert col in rows[0], col
    for r in rows:
        parts = [float(r[k]) for k in ("compile_s", "first_draw_s", "render_s", "readback_s", "compare_s")]
        # every phase was measured (a draw, a read-back and a comparison take time); compile and first
        # draw may round to nothing with Mesa's shader cache warm, never below it
        assert all(float(r[k]) > 0 for k in ("render_s", "readback_s", "compare_s")) and min(parts) >= 0
        assert float(r["time_per_scene_s"]) == pytest.approx(sum(parts), rel=1e-3)
        assert 0.0 <= float(r["error"]) <= 1.0
        assert r["cases"] == "2"  # the unreadable case was skipped, the other two graded
    assert any(r["pareto"] == "yes" for r in rows)
    # the mistake is caught and the solution passes at a usable resolution
    by = {r["config"]: r for r in rows}
    assert by["ours_128"]["mistakes_passed"] == "0" and by["ours_128"]["correct_failed"] == "0"


def test_watch_latency_row_and_target(smoke):
    _, out, _ = smoke
    with open(out / "bench.csv", newline="") as f:
        (row,) = [r for r in csv.DictReader(f) if r["config"].startswith("watch_save_to_json")]
    assert row["config"] == "watch_save_to_json_blinn_phong" and row["cases"] == "3"
    assert 0 < float(row["save_to_file_s"]) <= float(row["save_to_file_max_s"])
    assert row["pareto"] == ""  # a latency, not a configuration on the front
    text = (out / "summary.md").read_text()
    assert "`grader watch`, one assignment (blinn_phong): a save to the rewritten --json FILE" in text
    assert "(target <= 300 ms)" in text
    if shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome"):
        with open(out / "bench.csv", newline="") as f:
            (page,) = [r for r in csv.DictReader(f) if r["config"].startswith("watch_save_to_page")]
        assert page["config"] == "watch_save_to_page_blinn_phong" and page["cases"] == "3"
        # the page shows a save after its index.html was rewritten
        assert 0 < float(page["save_to_file_s"]) <= float(page["save_to_page_s"]) <= float(page["save_to_page_max_s"])
        assert "`grader watch --report`, one assignment (blinn_phong): a save to the served page" in text


def test_broken_case_is_named(smoke):
    proc, _, _ = smoke
    assert "broken/case.yaml" in proc.stderr


def test_scaling_and_skips(smoke):
    _, out, _ = smoke
    with open(out / "scaling.csv", newline="") as f:
        curves = {r["curve"] for r in csv.DictReader(f)}
    assert {"triangles", "resolution_render_readback", "resolution_compare", "scenes", "submissions"} <= curves
    text = (out / "summary.md").read_text()
    assert "slope" in text and "--jobs 2" in text
    with open(out / "skips.csv", newline="") as f:
        skips = list(csv.DictReader(f))
    names = " ".join(s["skip"] for s in skips)
    for word in ("planner", "references", "compile error", "absent assignment", "document cache",
                 "accepted variants"):
        assert word in names
    assert all(float(s["without_s"]) > 0 for s in skips)  # the cost a skip saves is measured
    # both sides measured, except where the skip is doing nothing at all (no job sent: 0 by definition)
    assert all(float(s["with_s"]) > 0 for s in skips if "no job sent" not in s["skip"])
    assert [float(s["with_s"]) for s in skips if "no job sent" in s["skip"]] == [0.0]


def test_texture_cost_and_uploads(smoke):
    """A textured scene against the same scene untextured, both measured; textures uploaded once per worker."""
    import json

    _, out, _ = smoke
    tex = json.loads((out / "bench.json").read_text())["meta"]["textures"]

    a = COURSE.load(tex["textured"]["assignment"])
    assert a.scenes[0].textures and not COURSE.load(tex["plain"]["assignment"]).scenes[0].textures
    assert tex["textured"]["resolution"] == tex["plain"]["resolution"] == list(a.scenes[0].resolution)
    for side in ("textured", "plain"):
        assert 0 < tex[side]["render_s"] < tex[side]["total_s"]  # the comparison adds to the draw
    assert tex["ratio_total"] == pytest.approx(tex["textured"]["total_s"] / tex["plain"]["total_s"])
    assert tex["solution_passed"]
    # the first grading in a fresh worker uploads each distinct texture once; nothing after is uploaded again
    assert tex["distinct_textures"] >= 2 and tex["uploads_first"] == tex["distinct_textures"]
    assert tex["uploads_second"] == 0 and tex["uploads_timing"] == 0
    text = (out / "summary.md").read_text()
    assert f"a textured scene ({a.name}/{a.scenes[0].name}" in text and "(target <= 1.5)" in text
    assert (f"uploaded {tex['distinct_textures']} textures the first time, 0 the second and 0 in the "
            f"{2 * tex['repeats']} timed renders after: holds") in text


def test_unwritable_out_is_a_clear_message(tmp_path):
    target = tmp_path / "a_file"
    target.write_text("x")
    proc = run_cli("bench", "--smoke", "--out", target / "sub", timeout=60)
    assert proc.returncode == 2
    assert "cannot write" in proc.stderr and "Traceback" not in proc.stderr


def test_pareto_front():
    rows = [{"config": "a", "time_per_scene_s": 1.0, "error": 0.0, "ssim_error": 0.1},
            {"config": "b", "time_per_scene_s": 2.0, "error": 0.0, "ssim_error": 0.05},
            {"config": "c", "time_per_scene_s": 3.0, "error": 0.0, "ssim_error": 0.2},
            {"config": "d", "time_per_scene_s": 0.5, "error": 0.5, "ssim_error": float("nan")}]
    pareto(rows)
    assert [r["pareto"] for r in rows] == ["yes", "yes", "no", "yes"]


def test_loglog_slope():
    xs = [1, 10, 100, 1000]
    assert loglog_slope(xs, [3 * x ** 2 for x in xs]) == pytest.approx(2.0)
    assert loglog_slope(xs, [5.0] * 4) == pytest.approx(0.0)
    assert math.isnan(loglog_slope([1], [1]))


def test_corpus_absent_and_picking(tmp_path):
    assert load_cases(tmp_path / "nowhere", "blinn_phong") == []
    cases = [Case("a", f"m{i}", False, "", "") for i in range(6)] + [Case("a", "ok", True, "", "")]
    chosen = pick(cases, (2, 1))
    assert [c.name for c in chosen] == ["m0", "m3", "ok"]
    assert pick(cases, (None, None)) == cases
