"""Gradescope's results.json from a grading result.

Format (Gradescope's autograder specification, gradescope/autograder_samples docs/specs.md): top-level
``score``, ``output``, ``visibility``, ``stdout_visibility``, ``tests``; per test ``name``,
``score``, ``max_score``, ``status`` ("passed"/"failed"), ``output``, ``visibility``. One test
per scene, named ``assignment / scene``. Written even when nothing could be graded: Gradescope
shows a submission without results.json as an autograder failure.

Hidden scenes follow the specification's rule for ``visibility`` (quoted in docs/batch-grading.md):
"``hidden``: test case will never be shown to students", and "Test cases with visibility set to
``hidden`` don't affect [the total], since they should only be used for tests which don't contribute
points to the total"; the top-level ``score`` "overrides total of tests if specified". Until the
hidden scenes are released (``released``: ``grader check --release-hidden``, which the exported
run_autograder passes when exported with ``--release-hidden``) each hidden scene is a ``hidden`` test of
0 of 0 points whose output gives staff its real result, and the top-level ``score`` and ``output`` are
the visible scenes' alone: nothing a student sees adds the hidden result up. Once released the hidden
tests are ``visible`` with their points, and ``score`` and ``output`` cover every scene.
"""

from __future__ import annotations

import json
from pathlib import Path

from . import INFRASTRUCTURE_MESSAGE, infrastructure_failure, publish, shown_to_student, summary_text
from ..result import AssignmentResult, SceneResult, Status, SubmissionResult

# a test's status in Gradescope's own vocabulary (its specification), not grader.result.Status
GRADESCOPE_PASSED, GRADESCOPE_FAILED = "passed", "failed"


def test_output(assignment: AssignmentResult, scene: SceneResult) -> str:
    if assignment.status is Status.NOT_SUBMITTED:
        return Status.NOT_SUBMITTED.words
    parts = [scene.message]  # the message already names SSIM and the gate's fraction
    if not scene.rendered and not assignment.status.rendered and not scene.timed_out and not scene.hidden:
        parts += [e.text for e in assignment.errors[:5]]
    return "\n".join(p for p in parts if p)


def failure_results(details: str) -> dict:
    """The grading machine failed (no OpenGL, no worker, the grader's own error): the student is told
    so, in plain words; the details go to a test only staff see."""
    return {
        "score": 0.0,
        "output": INFRASTRUCTURE_MESSAGE,
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "tests": [{"name": "autograder failure (staff only)", "score": 0.0, "max_score": 0.0, "status": GRADESCOPE_FAILED,
                   "output": details[:20_000], "visibility": "hidden"}],
    }


RELEASE_HINT = ("counts once the hidden scenes are released: regrade with an autograder exported with "
                "'grader export gradescope --release-hidden'")


def staff_output(assignment: AssignmentResult, scene: SceneResult) -> str:
    """A hidden scene's test before release (staff only): its real result, which the score leaves out."""
    verdict = "passed" if scene.passed else "failed"
    return (f"hidden scene, staff only: {scene.points or 0:g}/{scene.max_points:g} points, {verdict}; "
            f"{RELEASE_HINT}\n{test_output(assignment, scene)}").rstrip()


def results(result: SubmissionResult, released: bool = False) -> dict:
    """``released``: the hidden scenes count and are shown (after the instructor's release); before it
    they are staff-only tests of no points and the score is the visible scenes'."""
    failure = infrastructure_failure(result)
    if failure:
        return failure_results(failure)
    tests = []
    for a in result.assignments:
        for s in a.scenes:
            if not s.graded:
                continue
            withheld = s.hidden and not released
            tests.append({
                "name": f"{a.name} / {s.name}",
                "score": 0.0 if withheld else float(s.points or 0.0),
                "max_score": 0.0 if withheld else float(s.max_points),
                "status": GRADESCOPE_PASSED if s.passed else GRADESCOPE_FAILED,
                "output": staff_output(a, s) if withheld else test_output(a, s),
                "visibility": "hidden" if withheld else "visible",
            })
    shown = shown_to_student(result, released)
    return {
        # before release the visible scenes' points (the student view's score), which is also the sum of
        # the tests' scores; after it every scene's
        "score": round(float(shown.score), 6),
        "output": summary_text(shown),
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "tests": tests,
    }


def write(result: SubmissionResult, path: Path, released: bool = False) -> None:
    publish(Path(path), (json.dumps(results(result, released), indent=2) + "\n").encode())
