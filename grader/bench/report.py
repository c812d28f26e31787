"""bench.csv, scaling.csv, skips.csv, bench.png and summary.md from the measured rows (no GL)."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

from ..atomic import write_bytes, write_text

COLUMNS = ["config", "resolution", "msaa", "impl", "region", "window", "time_per_scene_s", "compile_s",
           "first_draw_s", "render_s", "readback_s", "compare_s", "error", "verdict_errors", "mistakes_passed",
           "correct_failed", "cases", "ssim_error", "ssim_error_p90", "pareto", "save_to_file_s",
           "save_to_file_max_s", "save_to_page_s", "save_to_page_max_s"]
WATCH_TARGET_S = 0.3  # grader watch: a save to the rewritten --json FILE, one assignment
WATCH_PAGE_TARGET_S = 0.3  # grader watch --report: a save to the served page showing it (issue 23)
TEXTURE_TARGET = 1.5  # issue 12: a textured scene costs at most 1.5x the same scene untextured


def pareto(rows: list, keys=("time_per_scene_s", "error", "ssim_error")) -> None:
    """Mark rows no other row beats on every key (lower is better) and strictly on one."""

    def val(r, k):
        v = r[k]
        return float("inf") if v is None or (isinstance(v, float) and math.isnan(v)) else float(v)

    for r in rows:
        dominated = any(all(val(o, k) <= val(r, k) for k in keys) and any(val(o, k) < val(r, k) for k in keys)
                        for o in rows if o is not r)
        r["pareto"] = "yes" if not dominated else "no"


def _fmt(v):
    if isinstance(v, float):
        if math.isnan(v):
            return ""
        return f"{v:.6g}"
    return v


def csv_text(rows: list, columns: list) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: _fmt(r.get(k, "")) for k in columns})
    return buf.getvalue()


def plot(rows: list, scaling: list, path: Path, default: str, error_kind: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(16, 5))
    for ax, key, label in ((axes[0], "error", error_kind), (axes[1], "ssim_error", "median |SSIM - 4x supersampled|")):
        for r in rows:
            x, y = r["time_per_scene_s"] * 1e3, r[key]
            if y is None or (isinstance(y, float) and math.isnan(y)):
                continue
            on = r["pareto"] == "yes"
            ax.scatter([x], [y], s=60 if r["config"] == default else 30, marker="*" if r["config"] == default else "o",
                       color="tab:red" if on else "tab:gray", zorder=3)
            ax.annotate(r["config"], (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
        front = sorted((r["time_per_scene_s"] * 1e3, r[key]) for r in rows if r["pareto"] == "yes"
                       and not (isinstance(r[key], float) and math.isnan(r[key])))
        if front:
            ax.plot([p[0] for p in front], [p[1] for p in front], color="tab:red", lw=0.8, alpha=0.5)
        ax.set_xscale("log")
        ax.set_xlabel("time per scene (ms, log)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].set_title("run time against error (red: Pareto front, star: default)")
    ax = axes[2]
    for curve in sorted({r["curve"] for r in scaling}):
        for jobs in (1, 2):
            pts = sorted((r["x"], r["seconds"]) for r in scaling if r["curve"] == curve and r["jobs"] == jobs)
            if len(pts) >= 2:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o",
                        label=f"{curve}" + (f" --jobs {jobs}" if curve == "submissions" else ""))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("triangles / pixels / scenes / submissions")
    ax.set_ylabel("seconds")
    ax.set_title("scaling (log-log)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    write_bytes(path, buf.getvalue())


def marginal_seconds(rows: list, jobs: int) -> float | None:
    """Slope b of seconds = a + b * submissions (least squares): the cost of one more submission."""
    pts = [(r["x"], r["seconds"]) for r in rows if r["jobs"] == jobs]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx else None


def _ms(x) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{1e3 * x:.2f}"


def watch_rows(watch: dict) -> list[dict]:
    """grader watch's latencies as bench.csv rows (not configurations: outside the Pareto front): a save to
    the rewritten --json FILE; with a page measured, a save to the served page showing it (and, in that
    row, to its index.html rewritten)."""
    rows = [{"config": f"watch_save_to_json_{watch['assignment']}", "cases": watch["saves"],
             "save_to_file_s": watch["median_s"], "save_to_file_max_s": watch["max_s"], "pareto": ""}]
    page = watch.get("page")
    if page:
        rows.append({"config": f"watch_save_to_page_{page['assignment']}", "cases": page["saves"],
                     "save_to_file_s": page["written_median_s"], "save_to_file_max_s": page["written_max_s"],
                     "save_to_page_s": page["page_median_s"], "save_to_page_max_s": page["page_max_s"],
                     "pareto": ""})
    return rows


def summary(rows, ratio, scaling, slopes, skips, meta, watch=None) -> tuple[str, dict]:
    default = next((r for r in rows if r["config"] == meta["default"]), None)
    targets = {}
    lines = [f"# grader bench ({meta['profile']})", "",
             f"Renderer: {meta['renderer']}; {meta['cpus']} CPUs ({meta['machine']}), Python {meta['python']}; "
             f"{meta['seconds']:.0f} s in all; 1-minute load average {meta.get('load_start', 0):.1f} at the start, "
             f"{meta.get('load_end', 0):.1f} at the end. Corpus: {meta['corpus']} "
             f"({'found, ' + str(meta['cases']) + ' cases' if meta['corpus_found'] else 'absent: error = SSIM only'}).",
             "", "## Targets", ""]
    r = ratio.get("ratio", float("nan"))
    targets["ratio"] = r <= 0.5
    lines.append(f"- full reference submission ({ratio['scenes']} scenes): shipped path {ratio['fast_s']:.3f} s, "
                 f"straightforward loop {ratio['naive_s']:.3f} s: ratio {r:.2f} (target <= 0.5): "
                 f"{'holds' if targets['ratio'] else 'MISSED'}")
    if default:
        rr = default["render_s"] + default["readback_s"]
        targets["compare"] = default["compare_s"] <= rr
        lines.append(f"- per scene at the default ({default['config']}): compare {_ms(default['compare_s'])} ms, "
                     f"render + readback {_ms(rr)} ms (target compare <= render + readback): "
                     f"{'holds' if targets['compare'] else 'MISSED'}")
        targets["pareto"] = default["pareto"] == "yes"
        lines.append(f"- the default configuration is {'on' if targets['pareto'] else 'NOT on'} the Pareto front "
                     f"(time, error, SSIM error)")
    if watch:
        targets["watch"] = watch["median_s"] <= WATCH_TARGET_S
        lines.append(f"- `grader watch`, one assignment ({watch['assignment']}): a save to the rewritten --json FILE "
                     f"{1e3 * watch['median_s']:.0f} ms median over {watch['saves']} saves (max "
                     f"{1e3 * watch['max_s']:.0f} ms; passing version {1e3 * watch['passing_median_s']:.0f} ms, "
                     f"failing with a hint {1e3 * watch['failing_median_s']:.0f} ms) (target <= "
                     f"{1e3 * WATCH_TARGET_S:.0f} ms): {'holds' if targets['watch'] else 'MISSED'}")
        page = watch.get("page")
        if page:
            targets["watch_page"] = page["page_median_s"] <= WATCH_PAGE_TARGET_S
            lines.append(f"- `grader watch --report`, one assignment ({page['assignment']}): a save to the served page "
                         f"showing it in headless Chromium {1e3 * page['page_median_s']:.0f} ms median over "
                         f"{page['saves']} saves (max {1e3 * page['page_max_s']:.0f} ms; passing version "
                         f"{1e3 * page['page_passing_median_s']:.0f} ms, failing "
                         f"{1e3 * page['page_failing_median_s']:.0f} ms; in the same run --json FILE "
                         f"{1e3 * page['json_median_s']:.0f} ms, index.html rewritten "
                         f"{1e3 * page['written_median_s']:.0f} ms; {page['late_at_target']} of {page['saves']} "
                         f"saves later than the target) (target <= {1e3 * WATCH_PAGE_TARGET_S:.0f} ms): "
                         f"{'holds' if targets['watch_page'] else 'MISSED'}")
        elif watch.get("page_skipped"):
            lines.append(f"- `grader watch --report`: the page not measured ({watch['page_skipped']})")
    tex = meta.get("textures")
    if tex:
        t, u = tex["textured"], tex["plain"]
        targets["textures"] = tex["ratio_total"] <= TEXTURE_TARGET
        lines.append(f"- a textured scene ({t['assignment']}/{t['scene']}, {t['resolution'][0]}x{t['resolution'][1]}) "
                     f"against the same scene untextured ({u['assignment']}'s solution), medians of {tex['repeats']}: "
                     f"render + readback {_ms(t['render_s'])} ms against {_ms(u['render_s'])} ms "
                     f"(x{tex['ratio_render']:.2f}); with the comparison {_ms(t['total_s'])} ms against "
                     f"{_ms(u['total_s'])} ms: x{tex['ratio_total']:.2f} (target <= {TEXTURE_TARGET}): "
                     f"{'holds' if targets['textures'] else 'MISSED'}")
        targets["texture_uploads"] = (tex["uploads_first"] == tex["distinct_textures"] and tex["uploads_second"] == 0
                                      and tex["uploads_timing"] == 0)
        lines.append(f"- textures uploaded once per worker: {t['assignment']}'s solution graded twice in one fresh "
                     f"worker ({tex['scenes']} scenes, {tex['distinct_textures']} distinct textures) uploaded "
                     f"{tex['uploads_first']} textures the first time, {tex['uploads_second']} the second and "
                     f"{tex['uploads_timing']} in the {2 * tex['repeats']} timed renders after: "
                     f"{'holds' if targets['texture_uploads'] else 'MISSED'}")
    subs = [x for x in scaling if x["curve"] == "submissions"]
    if subs:
        n = max(x["x"] for x in subs)
        r1 = next(x for x in subs if x["x"] == n and x["jobs"] == 1)
        r2 = next(x for x in subs if x["x"] == n and x["jobs"] == 2)
        t1, t2 = r1["seconds"], r2["seconds"]
        b1, b2 = marginal_seconds(subs, 1), marginal_seconds(subs, 2)
        if b1 and b2 and b1 > 0 and b2 > 0:
            # the target is on throughput, the rate a class is graded at: the slope of the fit, which
            # leaves out the once-per-run start-up that a whole run of a few submissions also pays
            targets["jobs"] = b1 / b2 >= 1.7
            counts = ", ".join(str(c) for c in sorted({x["x"] for x in subs}))
            lines.append(f"- batch throughput (slope of a least-squares fit of seconds against {counts} "
                         f"submissions): {b1:.3f} s per submission with --jobs 1, {b2:.3f} s with --jobs 2: "
                         f"x{b1 / b2:.2f} (target >= 1.7): {'holds' if targets['jobs'] else 'MISSED'}")
        side = next((x for x in scaling if x["curve"] == "side_by_side"), None)
        ceiling = ""
        if side and side["x"] == n:
            ceiling = (f"; two independent --jobs 1 runs of {n // 2} side by side took {side['seconds']:.1f} s, so "
                       f"two processes sharing nothing reach x{t1 / side['seconds']:.2f} on this machine and "
                       f"--jobs 2 gets {100 * side['seconds'] / t2:.0f} % of that")
        lines.append(f"- a whole `grader grade` run of {n} submissions, start-up included: --jobs 1 {t1:.1f} s, "
                     f"--jobs 2 {t2:.1f} s: x{t1 / t2:.2f}{ceiling}; CPU time {r1.get('cpu_s', float('nan')):.1f} s "
                     f"and {r2.get('cpu_s', float('nan')):.1f} s; 1-minute load average before each run "
                     f"{r1.get('load', float('nan')):.1f} and {r2.get('load', float('nan')):.1f} on {meta['cpus']} CPUs")
    lines += ["", "## Configurations (medians per scene; compile and first draw amortised over an assignment's "
              "scenes)", "",
              "| config | time/scene ms | compile | first draw | render | readback | compare | error | mistakes "
              "passed | correct failed | median SSIM err | Pareto |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for x in rows:
        lines.append(f"| {x['config']} | {_ms(x['time_per_scene_s'])} | {_ms(x['compile_s'])} | "
                     f"{_ms(x['first_draw_s'])} | {_ms(x['render_s'])} | {_ms(x['readback_s'])} | "
                     f"{_ms(x['compare_s'])} | {_fmt(x['error'])} | {x['mistakes_passed']} | {x['correct_failed']} | "
                     f"{_fmt(x['ssim_error'])} | {x['pareto']} |")
    lines += ["", f"Error: {meta['error_kind']}. SSIM error: |score - the score of supersampled (4x; 2x at "
              "1024), box-downsampled renders of both images at the configuration's own resolution, compared by "
              "our SSIM on the object region| (so a different window or the full frame also counts as error). "
              "`cases`: corpus cases a row was measured on (heavy rows: the timing cases only; --quick: 512 and 1024 once, on the first case).", "",
              "## The straightforward loop, one change at a time (full reference submission, seconds)", "",
              "| variant | seconds |", "|---|---|", f"| shipped path | {ratio['fast_s']:.3f} |"]
    for k, v in ratio.get("variants", {}).items():
        lines.append(f"| {k} | {v:.3f} |")
    if ratio.get("naive_phases"):
        lines += ["", "Straightforward loop phases (s): " + ", ".join(
            f"{k} {v:.3f}" for k, v in ratio["naive_phases"].items())]
    lines += ["", "## Scaling (log-log slope of seconds against x)", "", "| curve | jobs | points | slope |",
              "|---|---|---|---|"]
    for (curve, jobs), s in sorted(slopes.items()):
        pts = sorted((x["x"], x["seconds"]) for x in scaling if x["curve"] == curve and x["jobs"] == jobs)
        lines.append(f"| {curve} | {jobs} | " + ", ".join(f"{p[0]:g}: {p[1]:.4g} s" for p in pts) + f" | {s:.2f} |")
    lines += ["", "## What each skip saves (measured with and without it)", "",
              "| skip | with (ms) | without (ms) | saved | unit |", "|---|---|---|---|---|"]
    for name, with_s, without_s, unit in skips:
        saved = f"{100 * (1 - with_s / without_s):.0f} %" if without_s else ""
        lines.append(f"| {name} | {_ms(with_s)} | {_ms(without_s)} | {saved} | {unit} |")
    lines += ["", "NVIDIA figures: not yet measured (no GPU lent to this run).", ""]
    return "\n".join(lines), targets


def write_outputs(out: Path, rows, ratio, scaling, slopes, skips, meta, watch=None) -> dict:
    pareto(rows)
    write_text(out / "bench.csv", csv_text(rows + (watch_rows(watch) if watch else []), COLUMNS))
    write_text(out / "scaling.csv", csv_text(scaling, ["curve", "x", "jobs", "seconds", "cpu_s", "load"]))
    write_text(out / "skips.csv", csv_text([{"skip": n, "with_s": a, "without_s": b, "unit": u}
                                            for n, a, b, u in skips], ["skip", "with_s", "without_s", "unit"]))
    plot(rows, scaling, out / "bench.png", meta["default"], meta["error_kind"])
    text, targets = summary(rows, ratio, scaling, slopes, skips, meta, watch)
    write_text(out / "summary.md", text)
    import json

    raw = {"rows": rows, "ratio": ratio, "scaling": scaling, "skips": skips, "meta": meta, "watch": watch,
           "slopes": [[c, j, v] for (c, j), v in slopes.items()], "targets": targets}
    write_text(out / "bench.json", json.dumps(raw, indent=1, default=str))
    return targets
