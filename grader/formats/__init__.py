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

HIDDEN_PENDING = "hidden scene: graded after the deadline"
HIDDEN_NOTE = "hidden scenes are graded after the deadline"
WITHHELD_KEYS = ("ssim", "failing_fraction", "nonfinite_pixels", "tests", "resolution", "passed", "points", "hint")
NOT_SUBMITTED = "not_submitted"
INFRASTRUCTURE_MESSAGE = ("The autograder failed: a problem on the grading server, not in your submission. "
                          "Your instructor can see the details; please resubmit later or tell them.")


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
    """A hidden scene before the deadline: its name and points available, nothing of its outcome."""
    out = dict(scene)
    for key in WITHHELD_KEYS:
        if key in out:
            out[key] = None
    for key in ("timed_out", "time_limit_s", "reference_seconds"):
        out.pop(key, None)
    out["message"] = HIDDEN_PENDING
    return out


def student_view(document: dict) -> dict:
    """A copy of the document as a student may see it before the deadline: hidden scenes reduced
    to their name, and every assignment's score, max_score, passed and status over its visible
    scenes only (with hidden_scenes: how many are graded later), so no total gives them away."""
    doc = copy.deepcopy(document)
    for a in doc.get("assignments", []):
        hidden = [s for s in a["scenes"] if s.get("hidden")]
        if not hidden:
            continue
        visible = [s for s in a["scenes"] if not s.get("hidden")]
        a["scenes"] = [redact_scene(s) if s.get("hidden") else s for s in a["scenes"]]
        a["score"] = round(float(sum(s["points"] for s in visible)), 6)
        a["max_score"] = float(sum(s["max_points"] for s in visible))
        a["hidden_scenes"] = len(hidden)
        if a.get("status") in ("passed", "failed"):
            graded = [s for s in visible if s.get("graded", True)]
            a["status"] = "passed" if graded and all(s["passed"] for s in graded) else "failed"
        a["passed"] = a.get("status") == "passed"
    doc["view"] = "student"
    return doc


def infrastructure_failure(document: dict) -> str | None:
    """What went wrong on the grading machine (staff only), or None: no OpenGL, no worker, or the
    grader's own error in an assignment. Never the student's grade (gradable false; Gradescope's
    "the autograder failed")."""
    infra = document.get("infrastructure_error")
    if infra:
        return f"{infra.get('kind')}: {infra.get('message')}"
    errors = [f"{a['name']}: {'; '.join(a.get('errors') or [])}" for a in document.get("assignments", [])
              if a.get("status") == "error"]
    return "\n".join(errors) or None


def not_rendered(assignment: dict) -> bool:
    """The assignment's scenes were never rendered (compile error, missing file, crash, timeout)."""
    return assignment.get("status") not in (None, "passed", "failed")


def scene_rendered(assignment: dict, scene: dict) -> bool:
    return scene.get("ssim") is not None or assignment.get("status") in ("passed", "failed")


def scene_status(assignment: dict, scene: dict) -> str:
    """passed | partial | failed | timed_out | not_graded | not_submitted | hidden | <assignment status>."""
    if scene.get("hidden") and scene.get("passed") is None and not is_ungraded(scene):
        return "hidden"  # the student view before the deadline
    if is_ungraded(scene):
        return "not_graded"
    if scene.get("timed_out"):
        return "timed_out"
    if scene["passed"]:
        return "passed"
    if not scene_rendered(assignment, scene):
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
