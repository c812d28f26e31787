"""PrairieLearn's external-grader results.json from a grading result (and its images).

Format (PrairieLearn's own documentation, its docs/externalGrading.md): ``gradable``,
``score`` in [0, 1], ``message``, ``output``, ``images``, ``tests`` [{name, description,
points, max_points, message, output, images}], images as ``{label, url}`` with a data URL;
the file must stay under 1 MB. ``gradable`` is false when nothing could be compiled (every
assignment a compile error, missing file, crash or timeout, or an unusable folder):
PrairieLearn then does not count the attempt against the student.

PrairieLearn has no per-test visibility and shows ``score`` to the student at once, so until the
hidden scenes are released (``released``: ``grader check --release-hidden``, which the exported
entrypoint passes when the question's ``tests/release_hidden`` says ``true``) everything here is the
visible scenes': ``score`` is their points over their maximum, hidden scenes are left out of
``tests``, the message reads "visible scenes: 11/11 points; hidden scenes are graded after the
deadline" and ``output`` is the student view. Once released, ``score``, ``tests`` and the message
cover every scene. An infrastructure failure (no OpenGL, no worker, the grader's own error) is ``gradable: false``. Images (student render, reference, failing pixels) are attached to
the visible scenes that did not pass, in order, until :data:`IMAGE_BUDGET_BYTES` is used;
a 256x256 scene's three PNGs take about 60-130 KB as data URLs.
"""

from __future__ import annotations

import base64
import json
from pathlib import Path
from typing import Any

import numpy as np

from ..images import to_u8
from . import (HIDDEN_NOTE, INFRASTRUCTURE_MESSAGE, infrastructure_failure, publish, scene_outcome,
               shown_to_student, summary_text)
from ..result import Status, SubmissionResult

MAX_RESULTS_BYTES = 1_000_000  # PrairieLearn rejects larger results
IMAGE_BUDGET_BYTES = 700_000  # leaves room for the text


def data_url(array_u8: np.ndarray) -> str:
    from ..images import png_bytes

    return "data:image/png;base64," + base64.b64encode(png_bytes(array_u8)).decode("ascii")


def scene_images(images) -> list[dict]:
    """[student render, reference, failing pixels in red over the dimmed render] for one SceneImages."""
    student = to_u8(images.image)
    marked = (student // 3).copy()
    bad = np.asarray(images.failing, bool) | np.asarray(images.nonfinite, bool)
    marked[bad] = (255, 0, 0)
    return [{"label": "your render", "url": data_url(student)},
            {"label": "reference", "url": data_url(to_u8(images.reference))},
            {"label": f"pixels outside tolerance (red): {int(bad.sum())}", "url": data_url(marked)}]


def failure_results() -> dict:
    """The grading machine failed: not gradable, so the attempt costs the student nothing."""
    return {"gradable": False, "score": 0.0, "message": INFRASTRUCTURE_MESSAGE.replace(
        "please resubmit later or tell them", "this attempt does not count; please submit again later"),
        "output": "", "images": [], "tests": []}


def results(result: SubmissionResult, images: dict | None = None, released: bool = False) -> dict:
    """``released``: every scene counts and is listed; before it, the visible scenes alone (the score too)."""
    if infrastructure_failure(result):
        return failure_results()
    images = images or {}
    assignments = result.assignments
    gradable = any(a.status.rendered or a.status is Status.TIMED_OUT for a in assignments) and not result.errors
    shown = shown_to_student(result, released)
    score, top = shown.score, shown.max_score  # the student view's: the visible scenes' until release
    budget = IMAGE_BUDGET_BYTES
    tests: list[dict[str, Any]] = []
    skipped_images = 0
    for a in assignments:
        for s in a.scenes:
            if not s.graded or (s.hidden and not released):  # no per-test visibility: left out until release
                continue
            test: dict[str, Any] = {"name": f"{a.name} / {s.name}", "description": s.tests or "",
                                    "points": float(s.points or 0.0), "max_points": float(s.max_points),
                                    "message": s.message, "output": "", "images": []}
            if s.rendered and s.failing_fraction is not None:  # a rendered scene has both numbers
                test["output"] = (f"SSIM {s.ssim:.4f}; {100 * s.failing_fraction:.2f} % of the object's "
                                  f"pixels outside tolerance")
            elif a.errors and not s.timed_out:
                test["output"] = "\n".join(e.text for e in a.errors[:5])
            kept = images.get(a.name, {})
            pictures_of = [kept[label] for label in ([s.name] if not s.frames else
                                                     [f"{s.name}@{f.index}" for f in s.frames if not f.passed][:1])
                           if label in kept]
            if pictures_of and not s.passed:
                pictures = scene_images(pictures_of[0])
                size = sum(len(p["url"]) for p in pictures)
                if size <= budget:
                    test["images"] = pictures
                    budget -= size
                else:
                    skipped_images += 1
            if a.status is Status.NOT_SUBMITTED:
                test["message"], test["output"] = Status.NOT_SUBMITTED.words, ""
            test["status"] = scene_outcome(a, s)
            tests.append(test)
    later = any(a.hidden_scenes for a in shown.assignments)
    words = (f"visible scenes: {score:g}/{top:g} points; {HIDDEN_NOTE}" if later else
             f"all scenes: {score:g}/{top:g} points" + (" (the hidden scenes released)" if released and any(
                 s.hidden for a in assignments for s in a.scenes) else ""))
    message = (words if gradable else
               "nothing could be compiled or graded: this attempt does not count (see the output)")
    if skipped_images:
        message += f"; images of {skipped_images} scene(s) left out to keep the results under 1 MB"
    out: dict[str, Any] = {"gradable": bool(gradable), "score": score / top if top and gradable else 0.0,
                           "message": message, "output": summary_text(shown)[:100_000], "images": [],
                           "tests": tests}
    while len(json.dumps(out)) > MAX_RESULTS_BYTES:  # long driver logs: drop images, then text
        with_images = [t for t in tests if t["images"]]
        if with_images:
            with_images[-1]["images"] = []
        else:
            for t in tests:
                t["output"] = t["output"][:2000]
            out["output"] = out["output"][:20_000]
            break
    return out


def write(result: SubmissionResult, path: Path, images: dict | None = None, released: bool = False) -> None:
    publish(Path(path), (json.dumps(results(result, images, released)) + "\n").encode())
