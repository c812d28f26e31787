"""The report's HTML, built from the grading result's fields (pure: no I/O, no GL).

Plain HTML with inline CSS: it opens from disk in any browser, offline, and needs no
JavaScript. Everything that can come from a student (source lines, messages, file names)
goes through :func:`esc`; so does everything else, so nothing is trusted by accident.
"""

from __future__ import annotations

import html

from ..numbers import shown
from ..diagnosed import shows_sentence
from ..result import STALE_REFERENCE_NOTE, AssignmentResult, Hint, SceneResult, Status, SubmissionResult, Verdict
from ..rule import Rule
from .panels import BACKGROUND, FAILING, HEAT_STOPS, HEAT_TICKS, NONFINITE, css_rgb
from ..course.model import MODEL

CSS = """
:root { --pass: #1a7f37; --fail: #cf222e; --part: #9a6700; --muted: #57606a; --line: #d0d7de; }
* { box-sizing: border-box; }
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, Helvetica, Arial, sans-serif;
       margin: 0 auto; padding: 16px 24px 48px; max-width: 1180px; color: #1f2328; background: #fff; }
h1 { font-size: 22px; margin: 4px 0; } h2 { font-size: 19px; margin: 0 0 8px; } h3 { font-size: 16px; margin: 0; }
.meta, .muted { color: var(--muted); font-size: 13px; }
.badge { display: inline-block; padding: 1px 8px; border-radius: 10px; color: #fff; font-size: 12px;
         font-weight: 600; text-transform: uppercase; letter-spacing: .03em; vertical-align: 2px; }
.b-pass { background: var(--pass); } .b-fail { background: var(--fail); } .b-part { background: var(--part); }
.b-skip { background: #6e7781; }
table.summary { border-collapse: collapse; margin: 12px 0 20px; }
table.summary td, table.summary th { border-bottom: 1px solid var(--line); padding: 5px 10px; text-align: left;
                                     vertical-align: top; }
.chip { display: inline-block; margin: 2px 3px 2px 0; padding: 1px 7px; border-radius: 4px; font-size: 13px;
        text-decoration: none; border: 1px solid; white-space: nowrap; }
.c-pass { color: var(--pass); border-color: #8dd3a0; background: #f0fbf3; }
.c-fail { color: #fff; border-color: var(--fail); background: var(--fail); font-weight: 600; }
.c-part { color: #fff; border-color: var(--part); background: var(--part); }
.c-skip { color: var(--muted); border-color: var(--line); background: #f6f8fa; }
section.assignment { border-top: 3px solid var(--line); padding-top: 14px; margin-top: 26px; }
.errors { border-left: 4px solid var(--fail); background: #fff5f5; padding: 8px 12px; margin: 10px 0; }
.errors ul, .warnings ul { margin: 4px 0; padding-left: 20px; }
.warnings { border-left: 4px solid var(--part); background: #fffbeb; padding: 8px 12px; margin: 10px 0; }
.source { margin: 10px 0 16px; border: 1px solid var(--line); border-radius: 6px; overflow-x: auto; }
.source .file { background: #f6f8fa; padding: 4px 10px; font-weight: 600; border-bottom: 1px solid var(--line); }
table.code { border-collapse: collapse; font: 13px/1.4 ui-monospace, "SF Mono", Menlo, Consolas, monospace;
             width: 100%; }
table.code td { padding: 0 10px; white-space: pre; }
table.code td.ln { color: var(--muted); text-align: right; user-select: none; width: 1%; border-right: 1px solid
                   var(--line); }
table.code tr.hl td { background: #ffe3e3; } table.code tr.hl td.ln { color: var(--fail); font-weight: 700; }
table.code tr.note td { color: var(--fail); background: #fff5f5; font-weight: 600; }
table.code tr.hl.warn td { background: #fff3c4; } table.code tr.hl.warn td.ln { color: var(--part); }
table.code tr.note.warn td { color: var(--part); background: #fffbeb; }
table.code tr.gap td { color: var(--muted); background: #f6f8fa; }
details.scene { border: 1px solid var(--line); border-radius: 6px; margin: 10px 0; }
details.scene[open] { padding-bottom: 10px; }
details.scene.fail { border: 2px solid var(--fail); } details.scene.part { border: 2px solid var(--part); }
details.scene > summary { cursor: pointer; padding: 8px 12px; list-style-position: inside; }
details.scene > summary h3 { display: inline; margin-right: 8px; }
.scene-body { padding: 0 12px; }
.hidden-scene { border: 1px dashed var(--line); border-radius: 6px; margin: 10px 0; padding: 8px 12px; }
.diagnosis { font-weight: 600; margin: 6px 0; }
table.metrics { border-collapse: collapse; margin: 6px 0 10px; font-size: 14px; }
table.metrics td, table.metrics th { padding: 2px 12px 2px 0; text-align: left; }
.ok { color: var(--pass); font-weight: 600; } .bad { color: var(--fail); font-weight: 600; }
.panels { display: flex; flex-wrap: wrap; gap: 10px; }
figure { margin: 0; } figcaption { font-size: 13px; color: var(--muted); margin-top: 2px; }
figure img { display: block; max-width: 100%; height: auto; image-rendering: pixelated;
             border: 1px solid var(--line); background: #888; }
.legend { display: flex; flex-wrap: wrap; gap: 8px 28px; align-items: flex-start; font-size: 13px; margin-top: 8px; }
.scale { width: 300px; }
.scale .bar { height: 12px; border: 1px solid #999; }
.scale .ticks { display: flex; justify-content: space-between; font-size: 11px; color: var(--muted); }
.sw { display: inline-block; width: 12px; height: 12px; border: 1px solid #666; vertical-align: -1px;
      margin-right: 4px; }
.doc-errors { border: 2px solid var(--fail); background: #fff5f5; padding: 10px 14px; margin: 12px 0; }
.frames { display: flex; flex-wrap: wrap; gap: 6px; margin: 8px 0; }
figure.frame img { border: 2px solid var(--pass); } figure.frame.f-fail img { border: 3px solid var(--fail); }
.chips { display: flex; flex-wrap: wrap; }
.meta, .errors, .warnings, .diagnosis, .doc-errors, details.scene > summary { overflow-wrap: anywhere; }
table.metrics td:nth-child(2) { white-space: nowrap; }
/* a phone (420 px): nothing wider than the screen; only a code excerpt scrolls, inside its own box */
@media (max-width: 640px) {
  body { padding: 10px 10px 32px; }
  /* the summary's rows stack: assignment, result and points on a line, the scene chips below */
  table.summary, table.summary tbody, table.summary tr { display: block; }
  table.summary tr:first-child { display: none; }
  table.summary tr { border-bottom: 1px solid var(--line); padding: 6px 0; }
  table.summary td { display: inline-block; border: none; padding: 2px 8px 2px 0; }
  table.summary td:last-child { display: block; }
  .chip { white-space: normal; overflow-wrap: anywhere; }
  table.metrics td, table.metrics th { padding: 2px 8px 2px 0; }
  .scale { width: 100%; max-width: 300px; }
  details.scene > summary, .scene-body { padding-left: 8px; padding-right: 8px; }
  /* two-up: your render and the reference side by side, the heat map and the gate below them */
  .panels { display: grid; grid-template-columns: repeat(2, minmax(0, 1fr)); gap: 6px; }
  .panels figure, .panels figure img { width: 100%; min-width: 0; }
  figcaption { font-size: 12px; overflow-wrap: anywhere; }
  /* the source excerpt wraps instead of running off the screen */
  table.code td { white-space: pre-wrap; overflow-wrap: anywhere; word-break: break-all; }
  table.code td.ln { white-space: nowrap; word-break: normal; }
}
"""


def esc(value) -> str:
    return html.escape("" if value is None else str(value), quote=True)


_CLASS = {Verdict.PASS: "pass", Verdict.PARTIAL: "part", Verdict.FAIL: "fail", Verdict.TIMED_OUT: "fail",
          Verdict.NOT_RENDERED: "fail", Verdict.NOT_GRADED: "skip", Verdict.PENDING: "skip"}


def scene_class(assignment: AssignmentResult, scene: SceneResult) -> str:
    """pass | part | fail | skip: the scene's colour on the page."""
    return _CLASS[scene.verdict(assignment.status)]


def _badge(kind: str, text: str) -> str:
    return f'<span class="badge b-{kind}">{esc(text)}</span>'


def _points(x, y) -> str:
    return f"{x:g}/{y:g}"


def anchor(assignment: str, scene: str | None = None) -> str:
    # ids are only compared, never parsed: keep them to characters every browser takes in a fragment
    raw = assignment if scene is None else f"{assignment}--{scene}"
    return "r-" + "".join(c if c.isalnum() or c in "-_" else "_" for c in raw)


# ---------------------------------------------------------------------------------------------------------------
# compile errors with the student's own lines

MAX_EXCERPT_LINES = 20  # diagnosed lines shown per file; the error list above still names every one


def excerpt_ranges(lines_wanted, total: int, context: int = 2):
    """Merged 1-based inclusive ranges of ``context`` lines around each wanted line."""
    ranges: list[list[int]] = []
    for n in sorted(set(lines_wanted)):
        lo, hi = max(1, n - context), min(total, n + context)
        if ranges and lo <= ranges[-1][1] + 1:
            ranges[-1][1] = max(ranges[-1][1], hi)
        else:
            ranges.append([lo, hi])
    return ranges


def _caret(line: str, column) -> str:
    if not column or column < 1 or column > len(line) + 1:
        return ""
    # tabs kept, so the caret lines up under the student's own indentation
    return "".join(c if c == "\t" else " " for c in line[: column - 1]) + "^"


def source_block(file: str, source, diagnostics: list, assignment: str) -> str:
    """One file's excerpt: numbered lines, the diagnosed lines highlighted with their messages, and the
    line a message's text points at (``related_line``: "is a ';' missing at the end of line 22?") as well."""
    out = [f'<div class="source"><div class="file">{esc(file)}</div>']
    if isinstance(source, str) or source is None:  # could not read it again: say why, show the messages
        why = source or "the file could not be read again"
        out.append(f'<p class="muted" style="padding:0 10px">{esc(why)}</p></div>')
        return "".join(out)
    by_line: dict = {}
    pointed: dict = {}  # line -> the diagnostics (on other lines) whose message names it
    for d in diagnostics:
        if d.get("line") and 1 <= d["line"] <= len(source):
            if d["line"] in by_line or len(by_line) < MAX_EXCERPT_LINES:
                by_line.setdefault(d["line"], []).append(d)
                other = d.get("related_line")
                if other and other != d["line"] and 1 <= other <= len(source):
                    pointed.setdefault(other, []).append(d)
    out.append('<table class="code">')
    hi = len(source)
    for lo, hi in excerpt_ranges(set(by_line) | set(pointed), len(source)):
        if lo > 1:
            out.append('<tr class="gap"><td class="ln">&#8942;</td><td></td></tr>')
        for n in range(lo, hi + 1):
            text = source[n - 1]
            here = by_line.get(n, []) + pointed.get(n, [])
            if here:
                warn = " warn" if all(d.get("severity") == "warning" for d in here) else ""
                out.append(f'<tr class="hl{warn}" id="{anchor(assignment, f"{file}:{n}")}"><td class="ln">{n}</td>'
                           f'<td><code>{esc(text)}</code></td></tr>')
                for d in pointed.get(n, []):  # named by a message on another line: said here in a few words
                    kind = " warn" if d.get("severity") == "warning" else ""
                    out.append(f'<tr class="note{kind} related"><td class="ln"></td><td>the '
                               f'{esc(d.get("severity", "error"))} on line {d["line"]} points at this line</td></tr>')
                for d in by_line.get(n, []):
                    caret = _caret(text, d.get("column"))
                    if caret:
                        out.append(f'<tr class="note{warn}"><td class="ln"></td><td><code>{esc(caret)}</code></td></tr>')
                    kind = " warn" if d.get("severity") == "warning" else ""
                    out.append(f'<tr class="note{kind}"><td class="ln"></td><td>{esc(d.get("severity", "error"))}: '
                               f'{esc(d.get("message"))}</td></tr>')
            else:
                out.append(f'<tr><td class="ln">{n}</td><td><code>{esc(text)}</code></td></tr>')
    if hi < len(source):
        out.append('<tr class="gap"><td class="ln">&#8942;</td><td></td></tr>')
    out.append("</table></div>")
    return "".join(out)


# ---------------------------------------------------------------------------------------------------------------
# scenes

def heat_legend() -> str:
    stops = ", ".join(f"{css_rgb(c)} {100 * k / 8:g}%" for k, c in enumerate(HEAT_STOPS))
    ticks = "".join(f"<span>{t}</span>" for t in HEAT_TICKS)
    return (f'<div class="scale"><div>difference at the same pixel, largest channel, in 1/255 (log scale)</div>'
            f'<div class="bar" style="background: linear-gradient(to right, {stops})"></div>'
            f'<div class="ticks">{ticks}</div></div>')


def marks_legend(thresholds) -> str:
    tol = ""
    if thresholds is not None:
        size = 2 * thresholds.shift_radius + 1
        tol = (f" (a pixel fails when it lies more than {thresholds.tolerance:g}/255 outside the reference's "
               f"range over its {size}&times;{size} neighbourhood, so a thin glowing edge in the heat map need not fail)")
    return (f'<div><span class="sw" style="background:{css_rgb(FAILING)}"></span>rejected by the tolerance gate{tol}'
            f'<br><span class="sw" style="background:{css_rgb(NONFINITE)}"></span>NaN or Inf in your shader\'s output'
            f'<br><span class="sw" style="background:{css_rgb(BACKGROUND)}"></span>background (outside both objects)'
            f'</div>')


def _check(ok: bool) -> str:
    return '<span class="ok">&#10003;</span>' if ok else '<span class="bad">&#10007;</span>'


def metrics_table(scene: SceneResult, thresholds, partial, largest) -> str:
    rows = []
    ssim, frac, nonfinite = scene.ssim, scene.failing_fraction, scene.nonfinite_pixels
    rule = None if thresholds is None else Rule.of_thresholds(thresholds)  # each tick is the rule's
    if ssim is not None:  # each number printed so that its rounding never contradicts the tick beside it
        need = "" if thresholds is None else f"at least {thresholds.min_ssim:g}"
        ok = rule is None or rule.above_floor(ssim)
        rows.append(("SSIM", shown(ssim, None if thresholds is None else thresholds.min_ssim, 4), need, _check(ok)))
    if frac is not None:
        need = ""
        ok = True
        value = f"{100 * frac:.2f} %"
        if rule is not None:
            need = f"at most {100 * thresholds.max_failing_fraction:.2f} %"
            ok = rule.within_gate(frac)
            value = shown(frac, thresholds.max_failing_fraction, 2, 100) + " %"
            if partial is not None:
                need += (f"; up to {100 * partial.max_failing_fraction:.2f} % earns {partial.fraction:.0%} "
                         f"of the points")
                if not ok:
                    value = shown(frac, partial.max_failing_fraction, 2, 100) + " %"
        rows.append(("pixels rejected by the gate", value, need, _check(ok)))
    if nonfinite is not None:
        rows.append(("NaN/Inf pixels", f"{nonfinite:,}", "none", _check(nonfinite == 0)))
    if largest is not None:
        rows.append(("largest difference", f"{largest}/255", "", ""))
    body = "".join(f"<tr><th>{esc(a)}</th><td>{esc(b)}</td><td class=\"muted\">{esc(c)}</td><td>{d}</td></tr>"
                   for a, b, c, d in rows)
    return f'<table class="metrics">{body}</table>' if rows else ""


def hint_details(hint: Hint) -> str:
    """How clearly the render matched what the hint names: the margins, folded away."""
    what = "the starter template's render" if hint.kind == "template" else "that known mistake's render"
    matched, other = 100 * float(hint.matched_fraction), 100 * float(hint.next_best_fraction)
    return (f'<details class="hint-margin"><summary>why this hint</summary><p class="muted">'
            f'{matched:.1f} % of your render\'s pixels differ from {esc(what)}, against at least {other:.1f} % '
            f'from the reference and from every other known mistake: a hint is given only when one match is '
            f'at least three times closer than all others.</p></details>')


PANEL_CAPTIONS = (("student", "your render"), ("reference", "reference"),
                  ("difference", "difference (heat map)"), ("gate", "rejected pixels (magenta) on your render"))


def frame_strip(scene: SceneResult, info: dict) -> str:
    """An animated scene's frames side by side, your render of each, the failing ones marked."""
    strip = info.get("frames") or {}
    if not scene.frames or not strip:
        return ""
    cells = []
    for f in scene.frames:
        name = strip.get(f.index)
        mark = "pass" if f.passed else "fail"
        img = f'<img src="{esc(name)}" width="96" alt="frame {f.index}">' if name else ""
        cells.append(f'<figure class="frame f-{mark}">{img}<figcaption>{_MARKS[mark]} frame {f.index}'
                     f'{"" if f.passed else f" · {100 * (f.failing_fraction or 0):.1f} % rejected"}</figcaption></figure>')
    return f'<div class="frames">{"".join(cells)}</div>'


def scene_block(assignment: AssignmentResult, scene: SceneResult, info: dict) -> str:
    verdict = scene.verdict(assignment.status)
    kind = _CLASS[verdict]
    ident = anchor(assignment.name, scene.name)
    if scene.hidden:  # name and outcome only: no picture, number or sentence that gives it away
        return (f'<div class="hidden-scene" id="{ident}"><h3 style="display:inline">{esc(scene.name)}</h3> '
                f'{_badge(kind, verdict.label)} <span class="muted">hidden scene: '
                f'{"graded after the deadline" if verdict is Verdict.PENDING else "only its outcome is shown"}'
                f'</span></div>')
    files = info.get("files") or {}
    ssim, frac = scene.ssim, scene.failing_fraction
    brief = [f"{_points(scene.points or 0, scene.max_points)} points"]
    t = info.get("thresholds")
    if ssim is not None:
        brief.append(f"SSIM {shown(ssim, t.min_ssim if t else None, 4)}")
    if frac is not None:
        brief.append(f"{shown(frac, t.max_failing_fraction if t else None, 2, 100)} % rejected")
    if scene.nonfinite_pixels:
        brief.append(f"{scene.nonfinite_pixels:,} NaN/Inf")
    if scene.frames:
        brief.append(f"{sum(f.passed for f in scene.frames)} of {len(scene.frames)} frames pass")
    if scene.variant not in (None, MODEL):
        brief.append(f"{'matched' if scene.passed else 'closest to'} the accepted variant {scene.variant}")
    out = [f'<details class="scene {kind}" id="{ident}"{" open" if kind != "pass" and ssim is not None else ""}>',
           f'<summary><h3>{esc(scene.name)}</h3>{_badge(kind, verdict.label)} '
           f'<span class="muted">{esc(" · ".join(brief))}</span></summary><div class="scene-body">']
    unmatched = not scene.passed and scene.hint is None and scene.shows is not None
    if scene.tests and not unmatched:
        out.append(f'<p><b>What it tests:</b> {esc(scene.tests)}</p>')
    if not scene.passed and scene.reason_text:
        out.append(f'<p class="diagnosis">{esc(scene.reason_text)}</p>')
    if unmatched:  # no known mistake matches: said, with what the render shows, before what the scene tests
        out.append(f'<p class="diagnosis no-match">{esc(shows_sentence(scene.shows or []))}</p>')
        if scene.tests:
            out.append(f'<p><b>What it tests:</b> {esc(scene.tests)}</p>')
    if not scene.passed and scene.hint is not None:
        out.append(f'<p class="diagnosis">{esc(scene.hint.sentence)}</p>')
        out.append(hint_details(scene.hint))
    if scene.stale_reference:
        out.append(f'<p class="muted">{esc(STALE_REFERENCE_NOTE)}</p>')
    out.append(metrics_table(scene, info.get("thresholds"), info.get("partial"), info.get("largest")))
    if info.get("textures"):
        out.append('<p class="muted">textures: ' + "; ".join(f"<code>{esc(n)}</code> {esc(d)}"
                                                            for n, d in info["textures"]) + "</p>")
    out.append(frame_strip(scene, info))
    if files:
        if info.get("frame") is not None:
            out.append(f'<p class="muted">frame {info["frame"]}, the one furthest from the reference:</p>')
        out.append('<div class="panels">')
        for key, caption in PANEL_CAPTIONS:
            if key == "reference" and scene.variant not in (None, MODEL):
                caption = f"reference (accepted variant {scene.variant})"
            if key in files:
                w, h = info["size"]
                name = esc(files[key])
                out.append(f'<figure><a href="{name}"><img src="{name}" width="{w}" height="{h}" '
                           f'alt="{esc(caption)}"></a><figcaption>{esc(caption)}</figcaption></figure>')
        out.append("</div>")
        out.append(f'<div class="legend">{heat_legend()}{marks_legend(info.get("thresholds"))}</div>')
    out.append("</div></details>")
    return "".join(out)


# ---------------------------------------------------------------------------------------------------------------
# the page

def assignment_block(a: AssignmentResult, scene_info: dict, sources: dict) -> str:
    kind = "pass" if a.passed else "fail"
    out = [f'<section class="assignment" id="{anchor(a.name)}"><h2>{esc(a.name)} {_badge(kind, a.status.words)} '
           f'<span class="muted">{_points(a.score, a.max_score)} points</span></h2>']
    if a.errors:
        items = "".join(f"<li><code>{esc(e.text)}</code></li>" for e in a.errors)
        out.append(f'<div class="errors"><b>{"Error" if len(a.errors) == 1 else "Errors"}</b><ul>{items}</ul></div>')
    located: dict = {}
    for d in a.diagnostics:
        if d.get("line"):
            located.setdefault(d["file"], []).append(d)
    for file, diags in located.items():
        out.append(source_block(file, sources.get(file), diags, a.name))
    if a.warnings:
        items = "".join(f"<li><code>{esc(w.text)}</code></li>" for w in a.warnings)
        out.append(f'<div class="warnings"><b>Warnings</b><ul>{items}</ul></div>')
    if a.status is not Status.NOT_SUBMITTED:  # nothing to show per scene: its one error says it all
        for s in a.scenes:
            out.append(scene_block(a, s, scene_info.get((a.name, s.name), {})))
    out.append("</section>")
    return "".join(out)


_MARKS = {"pass": "&#10003;", "part": "&#189;", "fail": "&#10007;", "skip": "&#8211;"}


def summary_table(result: SubmissionResult) -> str:
    rows = []
    for a in result.assignments:
        kind = "pass" if a.passed else "fail"
        chips = "".join(f'<a class="chip c-{scene_class(a, s)}" href="#{anchor(a.name, s.name)}">'
                        f'{_MARKS[scene_class(a, s)]} {esc(s.name)}</a>' for s in a.scenes)
        chips = f'<div class="chips">{chips}</div>'  # they wrap onto more lines on a narrow screen
        rows.append(f'<tr><td><a href="#{anchor(a.name)}">{esc(a.name)}</a></td><td>{_badge(kind, a.status.words)}'
                    f'</td><td>{_points(a.score, a.max_score)}</td><td>{chips}</td></tr>')
    if not rows:
        return ""
    return ('<table class="summary"><tr><th>assignment</th><th>result</th><th>points</th><th>scenes</th></tr>'
            + "".join(rows) + "</table>")


def build_page(result: SubmissionResult, scene_info: dict, sources: dict, submission: str = "") -> str:
    """The whole index.html. ``scene_info[(assignment, scene)]``: files, size, thresholds, partial, largest,
    textures, frames; ``sources[file]``: the file's lines, or a sentence saying why it could not be read."""
    assignments = result.assignments
    passed = sum(a.passed for a in assignments)
    score, top = result.score, result.max_score
    headline = (f"{passed} of {len(assignments)} assignment{'s' if len(assignments) != 1 else ''} passed · "
                f"{score:g}/{top:g} points") if assignments else "nothing was graded"
    meta = [f"submission: {submission}"] if submission else []
    meta.append(f"grader {result.grader_version or '?'}")
    if result.renderer:
        meta.append(f"renderer: {result.renderer}")
    run = (result.watch or {}).get("run")
    if run is not None:  # grader watch: which re-grade this page shows
        changed = ", ".join((result.watch or {}).get("changed") or []) or "start"
        meta.append(f"watch run {run} ({changed})")
    body = "<body>" if run is None else f'<body data-run="{esc(run)}">'
    parts = ['<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">',
             '<meta name="viewport" content="width=device-width, initial-scale=1">',
             f"<title>Shader report: {esc(headline)}</title><style>{CSS}</style></head>{body}",
             f'<header><h1>Shader report</h1><p class="headline">{esc(headline)}</p>'
             f'<p class="meta">{esc(" · ".join(meta))}</p></header>']
    if result.errors:
        items = "".join(f"<li>{esc(e)}</li>" for e in result.errors)
        parts.append(f'<div class="doc-errors"><b>Nothing could be graded</b><ul>{items}</ul></div>')
    parts.append(summary_table(result))
    for a in assignments:
        parts.append(assignment_block(a, scene_info, sources))
    parts.append("</body></html>\n")
    return "".join(parts)
