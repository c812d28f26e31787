"""Scene time limits that follow from the reference solution's own cost, not from the machine's load.

A fixed wall-clock limit per assignment made scores depend on load: one shader whose loop runs
on a uniform scored 33, 44 and 44 of 44 on three runs (issue 16), and a timeout zeroed every
scene of the assignment. Here each scene's render has its own limit::

    limit = max(floor, factor x the reference solution's render time, measured in the same worker)

The reference is rendered just before the student's scene, in the same process, so a loaded
machine slows both alike and the verdict depends on the ratio, which load does not change.

Rules (docs/batch-grading.md, "Time limits"):

- Fast path: a scene's render may take ``floor`` without any measurement (``floor`` is at most
  the measured limit, so a render that finishes under it passes whatever the measurement).
  Correct shaders render the course's scenes in 2-30 ms; they never pay for a measurement.
- A scene that overruns is tried again in a fresh worker against its measured limit; a second
  overrun is final: that scene is ``timed_out`` (0 points), the others keep their verdicts, and
  grading goes on with the next scene. After a final timeout the remaining scenes are measured
  before their first try and not retried (the shader has shown that it overruns a fresh
  limit), which bounds an assignment whose every scene runs away.
- Without the solutions (a student bundle) nothing can be measured: the measured limit is
  ``UNMEASURED_LIMIT_S``.
- Compiling keeps the job's own limit (``--timeout``): a compiler that hangs is not retried.

The worker side is :class:`SceneWatch` (grader.grading calls it around each scene) and
:func:`reference_seconds`; the parent side is :func:`grade_with_limits`.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .result import AssignmentResult, SceneResult
    from .course.model import Assignment

FLOOR_S = 0.5  # covers a student program's JIT at its first draw (~40 ms here) and scheduling stalls
FACTOR = 100.0  # a correct but slower shader (loops, branches) stays far below it; a runaway loop is ~1000x
UNMEASURED_LIMIT_S = 2.0  # no solution to time (student bundle): 100 x the slowest reference scene here
REFERENCE_RUNS = 3  # the median of three renders: one stall does not move it


def scene_limit(reference_s: float | None, floor: float = FLOOR_S, factor: float = FACTOR) -> float:
    if reference_s is None:
        return max(floor, UNMEASURED_LIMIT_S)
    return max(floor, factor * reference_s)


# --- the worker's side ------------------------------------------------------------------------------------

def reference_seconds(state, course, assignment, scene) -> float | None:
    """The reference solution's render time for ``scene`` in this worker (median of three), or
    None where the solutions are not shipped. Cached per worker: a measuring worker is fresh."""
    key = ("reference_seconds", scene.assignment, scene.name, course)
    if key in state.cache:
        return state.cache[key]
    program_key = ("solution_program", scene.assignment, course)
    if program_key not in state.cache:
        if not (course.solutions_dir / scene.assignment).is_dir():
            state.cache[key] = None
            return None
        from .jobs import solution_program

        try:
            state.cache[program_key] = solution_program(state.renderer, course, assignment)[0]
        except RuntimeError:  # an unreadable or broken solution: the limit cannot follow from it
            state.cache[key] = None
            return None
    program = state.cache[program_key]
    from .draw import mesh_for, render_scene

    mesh_for(scene)  # built before the clock starts, as the student's render finds it
    runs = []
    for _ in range(REFERENCE_RUNS):
        t0 = time.perf_counter()
        render_scene(state.renderer, program, scene)
        runs.append(time.perf_counter() - t0)
    state.cache[key] = statistics.median(runs)
    return state.cache[key]


class SceneWatch:
    """Handed to grader.grading.grade_assignment by the grade job: arms each scene's limit, streams
    each scored scene to the parent (progress data), and leaves out the scenes the parent has."""

    def __init__(self, state, progress, course, assignment, skip=(), measured: bool = False,
                 floor: float = FLOOR_S, factor: float = FACTOR):
        self.state, self.progress, self.course, self.assignment = state, progress, course, assignment
        self.skip, self.measured, self.floor, self.factor = set(skip), measured, floor, factor

    def wanted(self, scene) -> bool:
        return scene.name not in self.skip

    def rendering(self, scene) -> None:
        reference = (reference_seconds(self.state, self.course, self.assignment, scene) if self.measured
                     else None)
        limit = scene_limit(reference, self.floor, self.factor) if self.measured else self.floor
        self.progress(f"rendering scene {scene.name}", limit=limit,
                      data={"scene": scene.name, "limit_s": limit, "reference_s": reference,
                            "measured": self.measured})

    def rendered(self, scene, following=None) -> None:
        """The grader's own work starts: no scene limit. ``following``: the scene whose first render
        is in flight meanwhile (grader.grading), named so a crash is not blamed on the comparison."""
        beside = f" (scene {following.name} rendering)" if following is not None else ""
        self.progress(f"comparing scene {scene.name}{beside}")

    def scored(self, scene, result) -> None:
        self.progress(f"scored scene {scene.name}", data={"scene": scene.name, "result": result})


# --- the parent's side ------------------------------------------------------------------------------------

@dataclass
class Limits:
    floor: float = FLOOR_S
    factor: float = FACTOR


@dataclass
class Attempts:
    """What the parent learnt about one assignment over its calls."""

    done: dict[str, SceneResult] = field(default_factory=dict)  # scene -> its result
    last_limit: dict = field(default_factory=dict)  # scene -> the last limit event
    overran: set = field(default_factory=set)  # scenes that overran once
    timed_out: dict = field(default_factory=dict)  # scene -> (limit event, tries): final
    calls: int = 0
    seconds: float = 0.0

    def take(self, result) -> str | None:
        """Record a call's events; the scene that was running when it stopped, if any."""
        self.calls += 1
        self.seconds += result.seconds
        running = None
        for event in result.events:
            if "result" in event:
                self.done[event["scene"]] = event["result"]
                if running == event["scene"]:  # the next scene's render may be in flight already
                    running = None
            elif "limit_s" in event:
                self.last_limit[event["scene"]] = event
                running = event["scene"]
        return running


def timed_out_scene(stub: SceneResult, event: dict[str, Any], tries: int) -> SceneResult:
    """The scene's result after its render overran its limit: 0 points, the limit as data."""
    from .result import Reason, ReasonKind, TimeLimit

    limit, reference = event["limit_s"], event.get("reference_s")
    if reference is not None:
        why = f"{limit:.2g} s, {limit / reference:.0f} x the reference solution's {1000 * reference:.0f} ms"
    else:
        why = f"{limit:.2g} s"
    again = " (tried twice)" if tries > 1 else ""
    return replace(stub, passed=False, points=0.0, time_limit=TimeLimit(limit, reference, tries),
                   reasons=[Reason(ReasonKind.TIMED_OUT, f"did not finish rendering within its limit of {why}{again}: an "
                                                f"endless or very long loop?", limit, reference)])


def assemble(assignment: Assignment, base: AssignmentResult | None, attempts: Attempts,
             stubs: list[SceneResult]) -> AssignmentResult:
    """The assignment's result from the scenes each call finished (in the YAML's order)."""
    from .grading import failed_before_rendering
    from .result import Message, Status

    out = replace(base) if base is not None else failed_before_rendering(assignment, Status.FAILED, [])
    own = {s.name: s for s in (base.scenes if base is not None else [])}
    scenes = []
    for stub in stubs:
        name = stub.name
        if name in attempts.timed_out:
            event, tries = attempts.timed_out[name]
            scenes.append(timed_out_scene(stub, event, tries))
        else:
            scenes.append(own.get(name) or attempts.done.get(name) or stub)
    out.scenes = scenes
    graded = [s for s in scenes if s.graded]
    if attempts.timed_out:
        names = [s.name for s in scenes if s.timed_out]
        rest = "; the other scenes are graded as usual" if len(names) < len(scenes) else ""
        out.status = Status.TIMED_OUT
        out.errors = list(out.errors) + [Message.error(
            f"{'scene' if len(names) == 1 else 'scenes'} {', '.join(names)} did not finish rendering within "
            f"{'its' if len(names) == 1 else 'their'} time limit (it follows from the reference solution's "
            f"own time on this machine){rest}")]
    elif out.status.rendered:
        out.status = Status.PASSED if graded and all(s.passed for s in graded) else Status.FAILED
    return out


def grade_with_limits(worker, assignment, kwargs: dict, timeout: float, limits: Limits | None = None):
    """Grade one assignment through ``worker`` under the scene limits above.

    Returns (JobResult of the last call, grader.result.AssignmentResult or None). None: the job failed
    as a whole (compile timeout, crash, internal error, no GL): the caller builds that result.
    """
    limits = limits or Limits()
    attempts = Attempts()
    stubs = None
    measured = False
    while True:
        skip = sorted(set(attempts.done) | set(attempts.timed_out))
        result = worker.call("grader.jobs.grade", timeout=timeout, skip=skip, measured=measured,
                             floor_s=limits.floor, factor=limits.factor, **kwargs)
        running = attempts.take(result)
        if result.status == "ok":
            if stubs is None and not attempts.timed_out and attempts.calls == 1:
                return result, result.value["result"]  # the usual case: one call, every scene
            stubs = stubs or _stubs(assignment)
            result.seconds = attempts.seconds
            return result, assemble(assignment, result.value["result"], attempts, stubs)
        if result.status != "timed_out" or running is None:
            if result.status == "timed_out" and attempts.done:  # the job's own limit, between scenes
                stubs = stubs or _stubs(assignment)
                for s in stubs:
                    if s.name not in attempts.done:
                        attempts.timed_out.setdefault(
                            s.name, ({"limit_s": timeout, "reference_s": None}, 1))
                result.seconds = attempts.seconds
                return result, assemble(assignment, None, attempts, stubs)
            result.seconds = attempts.seconds
            return result, None
        stubs = stubs or _stubs(assignment)
        final = running in attempts.overran or bool(attempts.timed_out)
        if final:
            tries = 2 if running in attempts.overran else 1
            attempts.timed_out[running] = (attempts.last_limit[running], tries)
        else:
            attempts.overran.add(running)
        measured = True  # from now on every scene is measured in its (fresh) worker first
        if len(attempts.done) + len(attempts.timed_out) == len(stubs):
            # every scene is decided; one more call (every scene skipped) brings back the build's
            # warnings and diagnostics, which the killed calls could not return
            result = worker.call("grader.jobs.grade", timeout=timeout, skip=[s.name for s in stubs],
                                 measured=False, floor_s=limits.floor, factor=limits.factor, **kwargs)
            attempts.seconds += result.seconds
            base = result.value["result"] if result.status == "ok" else None
            result.seconds = attempts.seconds
            return result, assemble(assignment, base, attempts, stubs)


def _stubs(assignment: Assignment) -> list[SceneResult]:
    from .grading import failed_before_rendering
    from .result import Status

    return failed_before_rendering(assignment, Status.FAILED, [], why="not rendered").scenes


__all__ = ["FLOOR_S", "FACTOR", "UNMEASURED_LIMIT_S", "scene_limit", "reference_seconds", "SceneWatch", "Limits",
           "grade_with_limits", "assemble"]
