"""Worker side of calibrate: grade each corpus case, keep the numbers (and some renders)."""

from __future__ import annotations


from ..grading import grade_assignment
from ..images import to_rgba8
from ..jobs import assignment_for, store_for


def score_cases(state, progress, assignment: str, cases: list, keep_images=()) -> dict:
    """``cases``: [(name, Sources)]. Returns per case the status and per scene SSIM, failing fraction, verdict;
    for the names in ``keep_images``, the RGBA8 render of every render (alpha = coverage)."""
    a = assignment_for(state, assignment)
    store = store_for(state)
    out = {}
    for name, sources in cases:
        progress(f"grading corpus case {assignment}/{name}")
        keep = name in keep_images
        outcome = grade_assignment(state.renderer, a, sources, store, keep_images=keep)
        result = outcome.result
        entry = {"status": result.status.value, "errors": [e.text for e in result.errors[:3]],
                 "scenes": {s.name: {"ssim": s.ssim, "failing_fraction": s.failing_fraction, "passed": s.passed,
                                     "nonfinite_pixels": s.nonfinite_pixels} for s in result.scenes}}
        if keep:  # by render: a scene, or each frame (scene@k) of an animated one
            entry["images"] = {n: to_rgba8(im.image, im.coverage) for n, im in outcome.images.items()}
        out[name] = entry
    return {"renderer": state.renderer.renderer, "stale": list(store.rendered), "cases": out}
