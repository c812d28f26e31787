"""The terminal view of a result document: a compact table, coloured on a terminal only.

One row per scene (assignment, scene, SSIM, gate, points, verdict) and a total per
assignment; then the errors as ``error: file:line:column: message`` (file:line:column is the
form editors and IDEs jump to), the diagnosis of each failed scene, the grand total, and the report's path
when one was written. Colour only when the stream is a terminal, NO_COLOR is unset
(https://no-color.org) and TERM is not "dumb". Hidden scenes show only name and outcome.
"""

from __future__ import annotations

import os
import sys

from .numbers import shown

_COLOURS = {"pass": "32", "fail": "31", "partial": "33", "dim": "2", "bold": "1"}


def use_colour(stream) -> bool:
    return bool(hasattr(stream, "isatty") and stream.isatty() and not os.environ.get("NO_COLOR")
                and os.environ.get("TERM") != "dumb")


def scene_verdict(scene: dict) -> str:
    if scene.get("graded", True) is False:
        return "not graded"
    if scene.get("passed") is None:  # a hidden scene in the student view
        return "after the deadline"
    if scene.get("timed_out"):
        return "timed out"
    if scene["passed"]:
        return "pass"
    return "partial" if (scene.get("points") or 0) > 0 else "fail"


def _where(d: dict) -> str:
    parts = [d.get("file") or "?"]
    if d.get("line"):
        parts.append(str(d["line"]))
        if d.get("column"):
            parts.append(str(d["column"]))
    return ":".join(parts)


def error_lines(assignment: dict) -> list[tuple[str, str]]:
    """(kind, text) per error and warning, located ones as file:line:column: message."""
    located = {}
    for d in assignment.get("diagnostics") or []:
        plain = f"{d['file']}:{d['line']}" if d.get("line") else d.get("file", "")
        tag = "" if d.get("severity") == "error" else "warning: "
        located[f"{plain}: {tag}{d.get('message', '')}"] = d
    out = []
    for kind, texts in (("error", assignment.get("errors") or []), ("warning", assignment.get("warnings") or [])):
        for text in texts:
            d = located.get(text)
            if d is not None:
                out.append((kind, f"{_where(d)}: {d.get('message', '')}"))
            else:
                out.append((kind, f"{text}" if text.startswith(assignment["name"]) else f"{assignment['name']}: {text}"))
    return out


def _split_messages(assignment: dict) -> tuple[dict, dict]:
    """({scene: (message without its hint, hint text)}, {hint text: [scene, ...]} for the hints
    that several visible failing scenes share). The hint is the scene's ``hint`` field; its
    sentence is the message's last one (grader/grading.py appends it)."""
    split, scenes = {}, {}
    for s in assignment["scenes"]:
        if s.get("hidden") or not s.get("message") or scene_verdict(s) not in ("fail", "partial"):
            continue
        hint = s.get("hint") or {}
        message, text = s["message"], hint.get("text")
        suffix = " " + hint.get("sentence", "")
        if text and message.endswith(suffix):
            message = message[: -len(suffix)]
        split[s["name"]] = (message, text)
        if text:
            scenes.setdefault(text, []).append(s["name"])
    return split, {h: names for h, names in scenes.items() if len(names) > 1}


def print_table(document: dict, stream=None, report=None) -> None:
    stream = stream or sys.stdout
    colour = use_colour(stream)

    def paint(text, what):
        code = _COLOURS.get(what)
        return f"\033[{code}m{text}\033[0m" if colour and code else text

    rows = [("assignment", "scene", "SSIM", "gate", "points", "verdict")]
    kinds = [None]
    errors, notes = [], []  # errors first: a compile error explains every scene below it
    for a in document["assignments"]:
        if a.get("status") == "not_submitted":  # one row, not one per scene
            rows.append((a["name"], "(not submitted)", "", "", f"{a['score']:g}/{a['max_score']:g}", "NOT SUBMITTED"))
            kinds.append("fail")
            errors += [("error:", "fail", text) for _, text in error_lines(a)]
            continue
        split, hinted = _split_messages(a)
        for s in a["scenes"]:
            verdict = scene_verdict(s)
            if s.get("hidden"):  # name and outcome only
                rows.append((a["name"], s["name"], "", "", "", f"{verdict} (hidden)"))
                kinds.append(verdict)
                continue
            limits = s.get("limits") or {}  # printed so that rounding never contradicts the verdict
            ssim = "-" if s.get("ssim") is None else shown(s["ssim"], limits.get("min_ssim"), 4)
            gate = ("-" if s.get("failing_fraction") is None
                    else shown(s["failing_fraction"], limits.get("max_failing_fraction"), 2, 100) + "%")
            rows.append((a["name"], s["name"], ssim, gate, f"{s['points']:g}/{s['max_points']:g}", verdict))
            kinds.append(verdict)
            if verdict in ("fail", "partial") and s.get("ssim") is not None and s.get("message"):
                message, hint = split[s["name"]]
                notes.append((f"{a['name']}/{s['name']}:", "partial", message if hint in hinted else s["message"]))
        for hint, scenes in hinted.items():  # said once, naming its scenes, not once per scene
            notes.append((f"{a['name']}:", "partial", f"Hint for {', '.join(scenes)}: the render {hint}."))
        rows.append((a["name"], "(total)", "", "", f"{a['score']:g}/{a['max_score']:g}",
                     "PASSED" if a["passed"] else a.get("status", "failed").upper().replace("_", " ")))
        kinds.append("pass" if a["passed"] else "fail")
        errors += [(f"{kind}:", "fail" if kind == "error" else "dim", text) for kind, text in error_lines(a)]
    notes = errors + notes
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for row, kind in zip(rows, kinds):
        cells = [c.ljust(w) for c, w in zip(row, widths)]
        if kind is None:
            line = paint("  ".join(cells).rstrip(), "bold")
        else:
            line = "  ".join(cells[:-1]) + "  " + paint(cells[-1].rstrip(), kind)
        print(line, file=stream)
    if notes:
        print(file=stream)
    for label, what, text in notes:
        print(f"{paint(label, what)} {text}", file=stream)
    score = sum(a["score"] for a in document["assignments"])
    top = sum(a["max_score"] for a in document["assignments"])
    passed = sum(a["passed"] for a in document["assignments"])
    missing = sum(a.get("status") == "not_submitted" for a in document["assignments"])
    later = any(a.get("hidden_scenes") for a in document["assignments"])
    print(file=stream)
    print(f"total {score:g}/{top:g} points{' on the visible scenes' if later else ''}; {passed} of "
          f"{len(document['assignments'])} assignment(s) passed{f', {missing} not submitted' if missing else ''} "
          f"({document.get('renderer') or 'renderer unknown'})", file=stream)
    if later:
        print("hidden scenes are graded after the deadline", file=stream)
    if report:
        print(f"report: {paint(str(report), 'bold')}", file=stream)
