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

The rule itself is grader/timelimits.py. The worker side is grader.jobs (:class:`grader.jobs.SceneWatch`,
which grader.grading calls around each scene, and :func:`grader.jobs.reference_seconds`); this module is the
parent side, :func:`grade_with_limits`: it calls the worker's grade job, and the worker imports nothing of it.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

from .jobs import grade
from .timelimits import FACTOR, FLOOR_S, UNMEASURED_LIMIT_S, Limits, scene_limit

if TYPE_CHECKING:
    from .jobs import GradeResult
    from .result import AssignmentResult, SceneResult
    from .course.model import Assignment
    from .sandbox import JobResult, Worker

# --- the parent's side ------------------------------------------------------------------------------------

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


def grade_with_limits(worker: Worker, assignment: Assignment, kwargs: dict, timeout: float,
                      limits: Limits | None = None) -> tuple[JobResult[GradeResult], AssignmentResult | None]:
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
        result = worker.call(grade, timeout=timeout, skip=skip, measured=measured,
                             floor_s=limits.floor, factor=limits.factor, **kwargs)
        running = attempts.take(result)
        if result.status == "ok" and result.value is not None:
            if stubs is None and not attempts.timed_out and attempts.calls == 1:
                return result, result.value.result  # the usual case: one call, every scene
            stubs = stubs or _stubs(assignment)
            result.seconds = attempts.seconds
            return result, assemble(assignment, result.value.result, attempts, stubs)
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
            result = worker.call(grade, timeout=timeout, skip=[s.name for s in stubs],
                                 measured=False, floor_s=limits.floor, factor=limits.factor, **kwargs)
            attempts.seconds += result.seconds
            base = result.value.result if result.status == "ok" and result.value is not None else None
            result.seconds = attempts.seconds
            return result, assemble(assignment, base, attempts, stubs)


def _stubs(assignment: Assignment) -> list[SceneResult]:
    from .grading import failed_before_rendering
    from .result import Status

    return failed_before_rendering(assignment, Status.FAILED, [], why="not rendered").scenes


__all__ = ["FLOOR_S", "FACTOR", "UNMEASURED_LIMIT_S", "scene_limit", "Limits", "grade_with_limits", "assemble"]
