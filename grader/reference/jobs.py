"""Worker-side job: render every scene of an assignment with its reference solution."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..compare import nonfinite_pixels
from ..jobs import assignment_for, render_with_solution, solution_program
from ..refstore import reference_label


class ReferenceRender(NamedTuple):
    """One render of the solution: what a stored reference is made of, and why it must not be one."""

    image: np.ndarray  # quantised to 8 bits
    coverage: np.ndarray
    problems: list[str]  # refstore.reference_problems: empty for a usable reference
    nonfinite: int  # NaN/Inf pixels inside the coverage


class RenderedReferences(NamedTuple):
    renderer: str
    scenes: dict[str, ReferenceRender]  # render label (a scene, or scene@k) -> its render


def render_assignment(state, progress, course, assignment: str, variant: str | None = None) -> RenderedReferences:
    """Per render (a scene, or each frame of an animated one) the solution's image, coverage, NaN/Inf
    count and the reasons it must not be a reference; of the model solution, or of the accepted
    ``variant``."""
    a = assignment_for(state, course, assignment)
    scenes = {}
    built = solution_program(state.renderer, course, a, variant=variant)
    try:
        for scene in (r for s in a.scenes for r in s.renders):
            progress(f"rendering reference {reference_label(scene, variant)}")
            image, coverage, frame, problems = render_with_solution(state.renderer, course, scene, a, built=built)
            scenes[scene.label] = ReferenceRender(image, coverage, problems,
                                                  int((nonfinite_pixels(frame.color) & coverage).sum()))
    finally:
        state.renderer.release(built[0])
    return RenderedReferences(state.renderer.renderer, scenes)
