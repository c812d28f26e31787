"""The terminal view of a grading result: a compact table, coloured on a terminal only.

One row per scene (assignment, scene, SSIM, gate, points, verdict) and a total per
assignment; then the errors as ``error: file:line:column: message`` (file:line:column is the
form editors and IDEs jump to), the diagnosis of each failed scene, the grand total, and the report's path
when one was written. Colour only when the stream is a terminal, NO_COLOR is unset
(https://no-color.org) and TERM is not "dumb". Hidden scenes show only name and outcome.
"""

from __future__ import annotations

import os
import sys
from dataclasses import replace
from pathlib import Path

from .numbers import shown
from .result import HIDDEN_NOTE, AssignmentResult, Status, SubmissionResult, Verdict
from .course.model import MODEL

_COLOURS = {"pass": "32", "fail": "31", "partial": "33", "dim": "2", "bold": "1"}


def use_colour(stream) -> bool:
    return bool(hasattr(stream, "isatty") and stream.isatty() and not os.environ.get("NO_COLOR")
                and os.environ.get("TERM") != "dumb")


def from_cwd(submission: Path | str | None, file: str | None) -> str | None:
    """A submission file (named relative to the submission, as the document names it) as the student
    types it from the shell's working folder: relative to that folder when the file is inside it, else
    the submission path as given joined with the file. ``file`` itself where it is no file of the
    submission (the linker's "program") or no submission is known."""
    if submission is None or not file:
        return file
    full = Path(submission) / file
    if not full.is_file():
        return file
    try:
        return full.resolve().relative_to(Path.cwd().resolve()).as_posix()
    except (ValueError, OSError):
        return Path(os.path.normpath(full)).as_posix()


def error_lines(assignment: AssignmentResult, submission: Path | str | None = None) -> list[tuple[str, str]]:
    """(kind, text) per error and warning, located ones as file:line:column: message, the file as the
    student types it from the working folder (:func:`from_cwd`; the document keeps it relative to the
    submission)."""
    out = []
    for kind, messages in (("error", assignment.errors), ("warning", assignment.warnings)):
        for m in messages:
            file = from_cwd(submission, m.file)
            if m.where:
                out.append((kind, f"{replace(m, file=file).where}: {m.message}"))
            elif m.file and m.message and file != m.file:  # a whole-file problem: "shader.frag: file is empty"
                out.append((kind, f"{file}: {m.message}"))
            else:
                out.append((kind, m.text if m.text.startswith(assignment.name) else f"{assignment.name}: {m.text}"))
    return out


def _shared_hints(assignment: AssignmentResult) -> dict:
    """{hint text: [scene, ...]} for the hints that several visible failing scenes share."""
    scenes: dict[str, list[str]] = {}
    for s in assignment.scenes:
        if s.hidden or s.hint is None or s.verdict(assignment.status) not in (Verdict.FAIL, Verdict.PARTIAL):
            continue
        scenes.setdefault(s.hint.text, []).append(s.name)
    return {h: names for h, names in scenes.items() if len(names) > 1}


_KIND = {Verdict.PASS: "pass", Verdict.PARTIAL: "partial", Verdict.FAIL: "fail"}


def print_table(result: SubmissionResult, stream=None, report=None, submission: Path | str | None = None) -> None:
    """``submission``: the folder graded, as given on the command line (error locations are printed
    relative to the working folder, :func:`from_cwd`)."""
    stream = stream or sys.stdout
    colour = use_colour(stream)

    def paint(text, what):
        code = _COLOURS.get(what)
        return f"\033[{code}m{text}\033[0m" if colour and code else text

    rows = [("assignment", "scene", "SSIM", "gate", "points", "verdict")]
    kinds: list[str | None] = [None]  # None: the header row
    errors, notes = [], []  # errors first: a compile error explains every scene below it
    for a in result.assignments:
        if a.status is Status.NOT_SUBMITTED:  # one row, not one per scene
            words = Status.NOT_SUBMITTED.words
            rows.append((a.name, f"({words})", "", "", f"{a.score:g}/{a.max_score:g}", words.upper()))
            kinds.append("fail")
            errors += [("error:", "fail", text) for _, text in error_lines(a, submission)]
            continue
        hinted = _shared_hints(a)
        for s in a.scenes:
            verdict = s.verdict(a.status)
            words = verdict.words
            kind = _KIND.get(verdict, "fail" if verdict in (Verdict.NOT_RENDERED, Verdict.TIMED_OUT) else "dim")
            if s.hidden:  # name and outcome only
                rows.append((a.name, s.name, "", "", "", f"{words} (hidden)"))
                kinds.append(kind)
                continue
            limits = s.limits  # printed so that rounding never contradicts the verdict
            ssim = "-" if s.ssim is None else shown(s.ssim, limits.min_ssim if limits else None, 4)
            gate = ("-" if s.failing_fraction is None
                    else shown(s.failing_fraction, limits.max_failing_fraction if limits else None, 2, 100) + "%")
            if verdict is Verdict.PASS and s.variant not in (None, MODEL):
                words = f"{words} (variant {s.variant})"  # an accepted variant's reference matched
            rows.append((a.name, s.name, ssim, gate, f"{s.points:g}/{s.max_points:g}", words))
            kinds.append(kind)
            if verdict in (Verdict.FAIL, Verdict.PARTIAL) and s.rendered:
                shared = s.hint is not None and s.hint.text in hinted
                text = replace(s, hint=None if shared else s.hint, stale_reference=False).message
                notes.append((f"{a.name}/{s.name}:", "partial", text))
        for hint, scenes in hinted.items():  # said once, naming its scenes, not once per scene
            notes.append((f"{a.name}:", "partial", f"Hint for {', '.join(scenes)}: the render {hint}."))
        stale = [s.name for s in a.scenes if s.stale_reference and not s.hidden]
        if stale:  # the course's state, not the student's: once per assignment, passing scenes included
            errors.append(("note:", "dim", f"{a.name}: the stored reference images of {', '.join(stale)} are out of "
                                           f"date (the scene or the solution changed since 'grader reference "
                                           f"build'): graded against the solution rendered now"))
        rows.append((a.name, "(total)", "", "", f"{a.score:g}/{a.max_score:g}", a.status.words.upper()))
        kinds.append("pass" if a.passed else "fail")
        errors += [(f"{kind}:", "fail" if kind == "error" else "dim", text) for kind, text in error_lines(a, submission)]
    notes = errors + notes
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for row, row_kind in zip(rows, kinds):
        cells = [c.ljust(w) for c, w in zip(row, widths)]
        if row_kind is None:
            line = paint("  ".join(cells).rstrip(), "bold")
        else:
            line = "  ".join(cells[:-1]) + "  " + paint(cells[-1].rstrip(), row_kind)
        print(line, file=stream)
    if notes:
        print(file=stream)
    for label, what, text in notes:
        print(f"{paint(label, what)} {text}", file=stream)
    passed = sum(a.passed for a in result.assignments)
    missing = sum(a.status is Status.NOT_SUBMITTED for a in result.assignments)
    later = any(a.hidden_scenes for a in result.assignments)
    print(file=stream)
    print(f"total {result.score:g}/{result.max_score:g} points{' on the visible scenes' if later else ''}; {passed} of "
          f"{len(result.assignments)} assignment(s) passed"
          f"{f', {missing} {Status.NOT_SUBMITTED.words}' if missing else ''} "
          f"({result.renderer or 'renderer unknown'})", file=stream)
    if later:
        print(HIDDEN_NOTE, file=stream)
    if report:
        print(f"report: {paint(str(report), 'bold')}", file=stream)
