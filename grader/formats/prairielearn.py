"""PrairieLearn's external-grader results.json from a check document (and its images).

Format (PrairieLearn external grading docs, ../shared/NOTES.md "Platforms"): ``gradable``,
``score`` in [0, 1], ``message``, ``output``, ``images``, ``tests`` [{name, description,
points, max_points, message, output, images}], images as ``{label, url}`` with a data URL;
the file must stay under 1 MB. ``gradable`` is false when nothing could be compiled (every
assignment a compile error, missing file, crash or timeout, or an unusable folder):
PrairieLearn then does not count the attempt against the student.

PrairieLearn has no per-test visibility, so hidden scenes carry no images and no values,
only their outcome. Images (student render, reference, failing pixels) are attached to
the visible scenes that did not pass, in order, until :data:`IMAGE_BUDGET_BYTES` is used;
a 256x256 scene's three PNGs take about 60-130 KB as data URLs.
"""

from __future__ import annotations

import base64
import json
from pathlib import Path

import numpy as np

from ..images import to_u8
from . import publish, is_ungraded, redact_scene, scene_status, student_view, summary_text

MAX_RESULTS_BYTES = 1_000_000  # PrairieLearn rejects larger results
IMAGE_BUDGET_BYTES = 700_000  # leaves room for the text
RENDERED = ("passed", "failed")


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


def results(document: dict, images: dict | None = None) -> dict:
    images = images or {}
    assignments = document.get("assignments", [])
    gradable = any(a.get("status") in RENDERED for a in assignments) and not document.get("errors")
    score = sum(a["score"] for a in assignments)
    top = sum(a["max_score"] for a in assignments)
    budget = IMAGE_BUDGET_BYTES
    tests, skipped_images = [], 0
    for a in assignments:
        for s in a["scenes"]:
            if is_ungraded(s):
                continue
            shown = redact_scene(s) if s.get("hidden") else s
            test = {"name": f"{a['name']} / {s['name']}", "description": shown.get("tests") or "",
                    "points": float(s["points"]), "max_points": float(s["max_points"]),
                    "message": shown.get("message") or "", "output": "", "images": []}
            if not s.get("hidden"):
                if s.get("ssim") is not None:
                    test["output"] = (f"SSIM {s['ssim']:.4f}; {100 * s['failing_fraction']:.2f} % of the object's "
                                      f"pixels outside tolerance")
                elif a.get("errors"):
                    test["output"] = "\n".join(a["errors"][:5])
                kept = images.get(a["name"], {}).get(s["name"])
                if kept is not None and not s["passed"]:
                    pictures = scene_images(kept)
                    size = sum(len(p["url"]) for p in pictures)
                    if size <= budget:
                        test["images"] = pictures
                        budget -= size
                    else:
                        skipped_images += 1
            test["status"] = scene_status(a, shown)
            tests.append(test)
    message = (f"{score:g}/{top:g} points" if gradable else
               "nothing could be compiled or graded: this attempt does not count (see the output)")
    if skipped_images:
        message += f"; images of {skipped_images} scene(s) left out to keep the results under 1 MB"
    out = {"gradable": bool(gradable), "score": score / top if top and gradable else 0.0,
           "message": message, "output": summary_text(student_view(document))[:100_000], "images": [],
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


def write(document: dict, path: Path, images: dict | None = None) -> None:
    publish(Path(path), (json.dumps(results(document, images)) + "\n").encode())
