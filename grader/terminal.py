"""The terminal view of a result document: a compact table, coloured on a terminal only."""

from __future__ import annotations

import os
import sys

_COLOURS = {"pass": "32", "fail": "31", "partial": "33", "dim": "2", "bold": "1"}


def _use_colour(stream) -> bool:
    return hasattr(stream, "isatty") and stream.isatty() and not os.environ.get("NO_COLOR") \
        and os.environ.get("TERM") != "dumb"


def print_table(document: dict, stream=None) -> None:
    stream = stream or sys.stdout
    colour = _use_colour(stream)

    def paint(text, what):
        return f"\033[{_COLOURS[what]}m{text}\033[0m" if colour else text

    rows = [("assignment", "scene", "SSIM", "gate", "points", "verdict")]
    kinds = [None]
    notes = []
    for a in document["assignments"]:
        for s in a["scenes"]:
            ssim = "-" if s["ssim"] is None else f"{s['ssim']:.4f}"
            gate = "-" if s.get("failing_fraction") is None else f"{100 * s['failing_fraction']:.2f}%"
            if s["passed"]:
                verdict = "pass"
            elif s["points"] > 0:
                verdict = "partial"
            else:
                verdict = "fail"
            rows.append((a["name"], s["name"], ssim, gate, f"{s['points']:g}/{s['max_points']:g}", verdict))
            kinds.append(verdict)
        rows.append((a["name"], "(total)", "", "", f"{a['score']:g}/{a['max_score']:g}",
                     "PASSED" if a["passed"] else a.get("status", "failed").upper().replace("_", " ")))
        kinds.append("pass" if a["passed"] else "fail")
        for e in a["errors"]:
            notes.append((a["name"], "error", e))
        for w in a["warnings"]:
            notes.append((a["name"], "warning", w))
        for s in a["scenes"]:
            if not s["passed"] and s["ssim"] is not None:
                notes.append((a["name"], s["name"], s["message"]))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for row, kind in zip(rows, kinds):
        cells = [c.ljust(w) for c, w in zip(row, widths)]
        line = "  ".join(cells).rstrip()
        if kind is None:
            line = paint(line, "bold")
        elif row[1] == "(total)":
            line = "  ".join(cells[:-1]) + "  " + paint(cells[-1].rstrip(), kind)
        else:
            line = "  ".join(cells[:-1]) + "  " + paint(cells[-1].rstrip(), kind)
        print(line, file=stream)
    if notes:
        print(file=stream)
    for name, what, text in notes:
        label = paint(f"{name} {what}:", "fail" if what == "error" else "dim" if what == "warning" else "partial")
        print(f"{label} {text}", file=stream)
    score = sum(a["score"] for a in document["assignments"])
    top = sum(a["max_score"] for a in document["assignments"])
    passed = sum(a["passed"] for a in document["assignments"])
    print(file=stream)
    print(f"total {score:g}/{top:g} points; {passed} of {len(document['assignments'])} assignment(s) passed "
          f"({document.get('renderer') or 'renderer unknown'})", file=stream)
