"""A render in flight while the grader compares the scene before it (grader.gl.Renderer.submit):
the overlap changes when pixels are read back, never which pixels or which verdict."""

from __future__ import annotations

from conftest import COURSE, solution


def read_back_early_probe(state, progress) -> dict:
    """Worker job: a render submitted, another drawn into the same framebuffer before it is collected."""
    import numpy as np

    from grader.draw import render_scene, submit_scene
    from grader.jobs import assignment_for, solution_program

    a = assignment_for(state, COURSE, "blinn_phong")
    program, _ = solution_program(state.renderer, COURSE, a)
    first, second = a.scenes[0].renders[0], a.scenes[1].renders[0]
    try:
        alone = render_scene(state.renderer, program, first)
        pending = submit_scene(state.renderer, program, first)
        other = render_scene(state.renderer, program, second)  # same size: the same framebuffer
        late = state.renderer.collect(pending)
        return {"same_size": first.resolution == second.resolution,
                "identical": bool(np.array_equal(alone.color, late.color, equal_nan=True)
                                  and np.array_equal(alone.coverage, late.coverage)),
                "other_differs": not np.array_equal(other.color, late.color, equal_nan=True)}
    finally:
        state.renderer.release(program)


def test_a_render_in_flight_is_read_back_before_the_next_draw_reuses_its_framebuffer(worker):
    out = worker.call(read_back_early_probe, timeout=120)
    assert out.status == "ok", out.detail
    assert out.value == {"same_size": True, "identical": True, "other_differs": True}


def grade_both_ways(state, progress, fragment: str) -> dict:
    """Worker job: one grade with each scene's first render in flight during the previous comparison,
    one with every render read back at once (no overlap); their result documents."""
    from grader import draw, grading, jobs

    a = jobs.assignment_for(state, COURSE, "blinn_phong")
    vert, _ = solution("blinn_phong")
    sources = grading.Sources(vert.encode(), fragment.encode())

    def once():
        doc = grading.grade_assignment(state.renderer, a, sources, jobs.store_for(state, COURSE),
                                       diagnose=jobs.diagnosis_for(state, COURSE, a.name, sources)).result.to_json()
        doc.pop("timings")
        return doc

    overlapped = once()

    def at_once(renderer, program, scene):
        pending = draw.submit_scene(renderer, program, scene)
        renderer.settle()
        return pending

    grading.submit_scene = at_once
    try:
        one_by_one = once()
    finally:
        grading.submit_scene = draw.submit_scene
    return {"overlapped": overlapped, "one_by_one": one_by_one}


def test_overlapped_rendering_grades_exactly_like_rendering_one_scene_at_a_time(worker):
    _, frag = solution("blinn_phong")
    wrong = frag.replace("max(dot(n, h), 0.0)", "dot(n, h)")  # NaN highlights: every scene compared in full
    assert wrong != frag
    out = worker.call(grade_both_ways, timeout=300, fragment=wrong)
    assert out.status == "ok", out.detail
    overlapped, one_by_one = out.value["overlapped"], out.value["one_by_one"]
    assert overlapped == one_by_one
    failing = [s for s in overlapped["scenes"] if not s["passed"]]
    assert len(failing) >= 2 and any(s.get("hint") for s in failing)  # several comparisons, a hint among them
