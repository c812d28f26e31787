"""The scene time limit's rule, shared by both sides of grading (pure: no GL, no worker).

    limit = max(floor, factor x the reference solution's render time, measured in the same worker)

The worker arms it around each scene's render (grader.jobs.SceneWatch); the parent picks the floor and
the factor and retries an overrun (grader/pacing.py, which says why a limit follows from the reference).
"""

from __future__ import annotations

from dataclasses import dataclass

FLOOR_S = 0.5  # covers a student program's JIT at its first draw (~40 ms here) and scheduling stalls
FACTOR = 100.0  # a correct but slower shader (loops, branches) stays far below it; a runaway loop is ~1000x
UNMEASURED_LIMIT_S = 2.0  # no solution to time (student bundle): 100 x the slowest reference scene here


@dataclass
class Limits:
    floor: float = FLOOR_S
    factor: float = FACTOR


def scene_limit(reference_s: float | None, floor: float = FLOOR_S, factor: float = FACTOR) -> float:
    if reference_s is None:
        return max(floor, UNMEASURED_LIMIT_S)
    return max(floor, factor * reference_s)
