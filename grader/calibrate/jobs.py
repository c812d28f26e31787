"""Worker side of calibrate: grade each corpus case, keep the numbers (and some renders)."""

from __future__ import annotations

import hashlib
import numpy as np

from ..grading import grade_assignment
from ..images import to_rgba8
from ..jobs import assignment_for, solution_program, store_for
from ..workerstate import AssignmentKey, CandidateParse
from .scores import CaseScores, SceneScores, ScoredCases


def assignment_in(state, course, assignment: str, assignment_text: str | None = None):
    """The assignment as its file says, or as ``assignment_text`` says (grader design's candidate scenes,
    parsed as if they were that file: its models and textures read from the course's folder)."""
    if assignment_text is None:
        return assignment_for(state, course, assignment)
    from ..course.parse import parse_assignment

    key, digest = AssignmentKey(course, assignment), hashlib.sha256(assignment_text.encode()).hexdigest()
    kept = state.candidate_assignments.get(key)
    if kept is None or kept.digest != digest:  # one candidate set per assignment at a time
        kept = state.candidate_assignments[key] = CandidateParse(digest, parse_assignment(course.file(assignment),
                                                                                          assignment_text))
    return kept.assignment


def score_cases(state, progress, course, assignment: str, cases: list, keep_images=(), assignment_text: str | None = None,
                scenes=None) -> ScoredCases:
    """``cases``: [(name, Sources)]. Returns per case (a scores.CaseScores) the status and per scene SSIM, failing
    fraction, verdict; for the names in ``keep_images``, the RGBA8 render of every render (alpha = coverage).
    ``assignment_text``: grade the scenes of that text instead of the file's (:func:`assignment_in`); ``scenes``:
    only these names."""
    import dataclasses

    a = assignment_in(state, course, assignment, assignment_text)
    if scenes is not None:
        a = dataclasses.replace(a, scenes=tuple(s for s in a.scenes if s.name in set(scenes)))
    store = store_for(state, course)
    out = {}
    for name, sources in cases:
        progress(f"grading corpus case {assignment}/{name}")
        keep = name in keep_images
        outcome = grade_assignment(state.renderer, a, sources, store, keep_images=keep)
        result = outcome.result
        scores = {s.name: SceneScores(s.ssim, s.failing_fraction, s.passed, s.nonfinite_pixels, s.variant)
                  for s in result.scenes}
        # by render: a scene, or each frame (scene@k) of an animated one
        images = {n: to_rgba8(im.image, im.coverage) for n, im in outcome.images.items()} if keep else None
        out[name] = CaseScores(result.status.value, scores, [e.text for e in result.errors[:3]], images)
    return ScoredCases(state.renderer.renderer, list(store.rendered), out)


def clipped_shares(state, progress, course, assignment: str, assignment_text: str | None = None,
                   scenes=None) -> dict[str, float]:
    """Per render label, the share of the reference solution's covered pixels whose unclamped output
    exceeds grader.coverage.CLIPPED_ABOVE in some channel: where a sum is clipped above 1."""
    from ..coverage import CLIPPED_ABOVE
    from ..draw import render_scene

    a = assignment_in(state, course, assignment, assignment_text)
    program, _ = solution_program(state.renderer, course, a)
    out = {}
    try:
        for scene in a.scenes:
            if scenes is not None and scene.name not in scenes:
                continue
            for r in scene.renders:
                progress(f"rendering the solution's unclamped output of {assignment}/{r.label}")
                frame = render_scene(state.renderer, program, r)
                covered = int(frame.coverage.sum())
                with np.errstate(invalid="ignore"):
                    over = (np.nan_to_num(frame.color, nan=0.0).max(axis=2) > CLIPPED_ABOVE) & frame.coverage
                out[r.label] = float(over.sum()) / covered if covered else 0.0
    finally:
        state.renderer.release(program)
    return out
