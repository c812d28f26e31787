"""The result document in the platforms' formats, and the student's view of it.

Writers: :mod:`.gradescope` (results.json), :mod:`.prairielearn` (results.json, images as
data URLs), :mod:`.junit` (XML for CI). Each reads a :class:`grader.result.SubmissionResult`'s
fields and writes atomically.

Hidden scenes (``hidden: true`` in the YAML) are graded, but until the instructor releases them
(``grader check --release-hidden``: docs/batch-grading.md, "Hidden scenes: who sees what") a student sees
only their name: :func:`grader.result.student_view` removes everything else (SSIM,
the gate's fraction, what the scene tests, the message, the points), and every total a student reads
covers the visible scenes only. Who sees what:

- ``grader check`` prints the student view when the package is a student bundle
  (``grader export student``: no reference/solutions/ folder) or with ``--view student``;
  in the instructor's repository it prints everything (``--view instructor``).
- Gradescope: before release the top-level ``score`` and ``output`` are the visible scenes' and each
  hidden scene is a test for staff only (``visibility: "hidden"``, 0 of 0 points, its result in its
  output); after release the hidden tests are visible and count.
- PrairieLearn (no per-test visibility; it shows ``score`` at once): before release the score, the
  message, the output and the tests are the visible scenes'; after release they are all scenes'.
- ``grader grade`` (the TA's gradebook) keeps everything.
"""

from __future__ import annotations

import os

from ..result import HIDDEN_NOTE, HIDDEN_PENDING, SubmissionResult, student_view

__all__ = ["HIDDEN_NOTE", "HIDDEN_PENDING", "INFRASTRUCTURE_MESSAGE", "default_view", "infrastructure_failure",
           "publish", "scene_outcome", "shown_to_student", "student_view", "summary_text"]

INFRASTRUCTURE_MESSAGE = ("The autograder failed: a problem on the grading server, not in your submission. "
                          "Your instructor can see the details; please resubmit later or tell them.")


def publish(path, data: bytes) -> None:
    """Atomic write (grader.atomic gives the usual permissions: a platform may read as another user)."""
    from ..atomic import write_bytes

    write_bytes(path, data)


def default_view(course) -> str:
    """'student' in a student bundle (no solutions shipped), 'instructor' in the course repository
    (``course``: a grader.course.Course); GRADER_VIEW, read when asked, says otherwise."""
    forced = os.environ.get("GRADER_VIEW")
    if forced in ("student", "instructor"):
        return forced
    return "instructor" if course.solutions_dir.is_dir() else "student"


def shown_to_student(result: SubmissionResult, released: bool = False) -> SubmissionResult:
    """What a student may see of ``result``: the student view (hidden scenes withheld, totals over the
    visible scenes) until the hidden scenes are released, then everything."""
    return result if released else student_view(result)


def infrastructure_failure(result: SubmissionResult) -> str | None:
    """What went wrong on the grading machine (staff only), or None: no OpenGL, no worker, or the
    grader's own error in an assignment. Never the student's grade (gradable false; Gradescope's
    "the autograder failed")."""
    infra = result.infrastructure_error
    if infra:
        return f"{infra.get('kind')}: {infra.get('message')}"
    errors = [f"{a.name}: {'; '.join(e.text for e in a.errors)}" for a in result.assignments if a.status.infrastructure]
    return "\n".join(errors) or None


def scene_outcome(assignment, scene) -> str:
    """One test's status word (:attr:`grader.result.Verdict.outcome`): passed | partial | failed | timed_out |
    not_graded | hidden, or the assignment's status (compile_error, missing, not_submitted, crashed, ...)
    where nothing was rendered."""
    outcome = scene.verdict(assignment.status).outcome
    return assignment.status.value if outcome is None else outcome


def summary_text(result: SubmissionResult) -> str:
    """A short text of the whole result (errors included), as a student may see it."""
    from ..terminal import print_table
    import io

    lines = [f"grader: {e}" for e in result.errors]
    if result.assignments:
        buf = io.StringIO()
        print_table(result, buf)
        lines.append(buf.getvalue().rstrip())
    return "\n".join(lines) + "\n"
