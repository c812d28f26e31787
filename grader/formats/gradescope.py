"""Gradescope's results.json from a grading result.

Format (Gradescope's autograder specification, gradescope/autograder_samples docs/specs.md): top-level
``score``, ``output``, ``visibility``, ``stdout_visibility``, ``tests``; per test ``name``,
``score``, ``max_score``, ``status`` ("passed"/"failed"), ``output``, ``visibility``. One test
per scene, named ``assignment / scene``. Hidden scenes keep their details but are
``after_due_date``: Gradescope shows them to the student once the deadline has passed. The
top-level output is the student view (no hidden details). Written even when nothing could
be graded: Gradescope shows a submission without results.json as an autograder failure.
"""

from __future__ import annotations

import json
from pathlib import Path

from . import INFRASTRUCTURE_MESSAGE, infrastructure_failure, publish, student_view, summary_text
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


def results(result: SubmissionResult) -> dict:
    failure = infrastructure_failure(result)
    if failure:
        return failure_results(failure)
    tests = []
    for a in result.assignments:
        for s in a.scenes:
            if not s.graded:
                continue
            tests.append({
                "name": f"{a.name} / {s.name}",
                "score": float(s.points or 0.0),  # None only in the student view, never written here
                "max_score": float(s.max_points),
                "status": GRADESCOPE_PASSED if s.passed else GRADESCOPE_FAILED,
                "output": test_output(a, s),
                "visibility": "after_due_date" if s.hidden else "visible",
            })
    return {
        "score": round(float(result.score), 6),
        # the student view: visible points only and "hidden scenes are graded after the deadline",
        # never the total (Gradescope itself withholds the total while after_due_date tests exist)
        "output": summary_text(student_view(result)),
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "tests": tests,
    }


def write(result: SubmissionResult, path: Path) -> None:
    publish(Path(path), (json.dumps(results(result), indent=2) + "\n").encode())
