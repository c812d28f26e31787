"""Worker-side job: render every scene of an assignment with its reference solution."""

from ..compare import nonfinite_pixels
from ..jobs import assignment_for, render_with_solution, solution_program
from ..refstore import reference_label


def render_assignment(state, progress, course, assignment: str, variant: str | None = None) -> dict:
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
            scenes[scene.label] = {"image": image, "coverage": coverage, "problems": problems,
                                  "nonfinite": int((nonfinite_pixels(frame.color) & coverage).sum())}
    finally:
        state.renderer.release(built[0])
    return {"renderer": state.renderer.renderer, "scenes": scenes}
