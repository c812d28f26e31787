"""The result document in the platforms' formats, and the student's view of it.

Writers: :mod:`.gradescope` (results.json), :mod:`.prairielearn` (results.json, images as
data URLs), :mod:`.junit` (XML for CI). Each takes the check document and writes atomically.

Hidden scenes (``hidden: true`` in the YAML) are graded, but a student sees only their name
and outcome until the deadline: :func:`student_view` removes everything else (SSIM, the
gate's fraction, what the scene tests, the message). Who sees what (docs/batch-grading.md):

- ``grader check`` prints the student view when the package is a student bundle
  (``grader export student``: no reference/solutions/ folder) or with ``--view student``;
  in the instructor's repository it prints everything (``--view instructor``).
- Gradescope gets the details, with ``visibility: after_due_date`` on the hidden tests
  (Gradescope itself withholds them); its top-level ``output`` is the student view.
- PrairieLearn has no per-test visibility: hidden tests carry no images and no values.
- ``grader grade`` (the TA's gradebook) keeps everything.
"""

from __future__ import annotations

import copy
import os

from ..paths import SOLUTIONS_DIR

HIDDEN_PASSED = "hidden scene: passed (details after the deadline)"
HIDDEN_FAILED = "hidden scene: not passed (details after the deadline)"
WITHHELD_KEYS = ("ssim", "failing_fraction", "nonfinite_pixels", "tests", "resolution", "hint")


def publish(path, data: bytes) -> None:
    """Atomic write (grader.atomic gives the usual permissions: a platform may read as another user)."""
    from ..atomic import write_bytes

    write_bytes(path, data)


def default_view() -> str:
    """'student' in a student bundle (no solutions shipped), 'instructor' in the course repository."""
    forced = os.environ.get("GRADER_VIEW")
    if forced in ("student", "instructor"):
        return forced
    return "instructor" if SOLUTIONS_DIR.is_dir() else "student"


def is_ungraded(scene: dict) -> bool:
    """A scene this run could not grade (a hidden scene whose reference a student bundle lacks)."""
    return scene.get("graded", True) is False


def redact_scene(scene: dict) -> dict:
    out = dict(scene)
    for key in WITHHELD_KEYS:
        if key in out:
            out[key] = None
    if not is_ungraded(scene):
        out["message"] = HIDDEN_PASSED if scene["passed"] else HIDDEN_FAILED
    return out


def student_view(document: dict) -> dict:
    """A copy of the document with the hidden scenes reduced to name and outcome."""
    doc = copy.deepcopy(document)
    for a in doc.get("assignments", []):
        a["scenes"] = [redact_scene(s) if s.get("hidden") else s for s in a["scenes"]]
    doc["view"] = "student"
    return doc


def not_rendered(assignment: dict) -> bool:
    """The assignment's scenes were never rendered (compile error, missing file, crash, timeout)."""
    return assignment.get("status") not in (None, "passed", "failed")


def scene_status(assignment: dict, scene: dict) -> str:
    """passed | partial | failed | not_graded | <assignment status> (compile_error, crashed, ...)."""
    if is_ungraded(scene):
        return "not_graded"
    if scene["passed"]:
        return "passed"
    if not_rendered(assignment):
        return assignment["status"]
    return "partial" if scene["points"] > 0 else "failed"


def summary_text(document: dict) -> str:
    """A short text of the whole document (errors included), as a student may see it."""
    from ..terminal import print_table
    import io

    lines = [f"grader: {e}" for e in document.get("errors", [])]
    if document.get("assignments"):
        buf = io.StringIO()
        print_table(document, buf)
        lines.append(buf.getvalue().rstrip())
    return "\n".join(lines) + "\n"
