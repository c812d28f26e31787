"""Worker-side job: render every scene of an assignment with its reference solution."""

from ..compare import nonfinite_pixels
from ..jobs import assignment_for, render_with_solution


def render_assignment(state, progress, assignment: str) -> dict:
    a = assignment_for(state, assignment)
    scenes = {}
    for scene in a.scenes:
        progress(f"rendering reference {assignment}/{scene.name}")
        image, coverage, frame = render_with_solution(state.renderer, scene)
        scenes[scene.name] = {"image": image, "coverage": coverage,
                              "nonfinite": int((nonfinite_pixels(frame.color) & coverage).sum())}
    return {"renderer": state.renderer.renderer, "scenes": scenes}
