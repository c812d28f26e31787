"""What a worker keeps between jobs: one named field per thing, each keyed by what it depends on.

A :class:`grader.sandbox.Worker` holds one :class:`WorkerState` for its life and hands it to every job
(``f(state, progress, **kwargs)``). A job's ``course=`` arrives as a fresh copy each call (its own parse cache is
empty), so what depends on a course or an assignment is kept here, under a key naming it: a
:class:`grader.course.Course` (equal and hashable by its folder), an :class:`AssignmentKey` or a
:class:`SceneKey`. The fields are filled by the job modules' helpers (grader.jobs ``assignment_for``,
``store_for``, ``mistake_store``, ``reference_seconds``; the bench's, calibrate's, design's and robustness'
own); nothing here imports them, nor GL: the parent imports this module too (grader.sandbox), and a student
bundle ships it, so it names no instructor-only module either (grader/export/command.py INSTRUCTOR_ONLY).
Meshes are not kept here: grader.draw builds each once per process (``mesh_for``), in a worker or not.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

if TYPE_CHECKING:
    import numpy as np

    from .cache import DocCache
    from .compare import ReferenceStats
    from .course import Course
    from .course.model import Assignment
    from .diagnosis import MistakeStore
    from .gl import Program, Renderer
    from .refstore import ReferenceStore


class AssignmentKey(NamedTuple):
    """One assignment of one course."""

    course: Course
    assignment: str


class SceneKey(NamedTuple):
    """One scene of one assignment of one course."""

    course: Course
    assignment: str
    scene: str


class CandidateParse(NamedTuple):
    """An assignment parsed from a text other than its file (grader design's candidate scenes)."""

    digest: str  # SHA-256 of the text
    assignment: Assignment


@dataclass
class DesignPrograms:
    """The programs grader design renders candidates with, built once per worker (grader/design/jobs.py)."""

    solution: Program
    variants: dict[str, Program] = field(default_factory=dict)  # accepted variant -> its solution's program
    cases: dict[str, Program | None] = field(default_factory=dict)  # sources' digest -> program (None: no build)

    def all(self) -> list[Program]:
        return [self.solution, *self.variants.values(), *(p for p in self.cases.values() if p is not None)]


class OracleKey(NamedTuple):
    """The oracle's render of one render of a scene (grader/robustness.py)."""

    assignment: str
    label: str
    render_hash: str
    pow_error: int


class BenchReferenceKey(NamedTuple):
    """The bench's solution render of a scene at a resolution, MSAA and supersampling factor."""

    course: Course
    assignment: str
    scene: str
    resolution: tuple[int, int]
    msaa: int
    factor: int


class BenchReference(NamedTuple):
    image: np.ndarray
    coverage: np.ndarray
    stats: ReferenceStats | None  # at factor 1 only (grader/bench/jobs.py)


@dataclass
class WorkerState:
    """What a worker keeps between jobs. The renderer (one GL context) is opened on first use."""

    _renderer: Renderer | None = field(default=None, repr=False)
    # grading (grader/jobs.py): each course's parsed assignments, reference stores and known-mistake stores
    assignments: dict[AssignmentKey, Assignment] = field(default_factory=dict)
    stores: dict[Course, ReferenceStore] = field(default_factory=dict)
    mistake_stores: dict[Course, MistakeStore] = field(default_factory=dict)
    doc_cache: DocCache | None = None  # the graded-document cache (grader/cache.py), opened by the first grading
    # scene time limits (grader.jobs.reference_seconds): the solution built to be timed, and its times
    # (None: nothing to time, the solutions are not shipped or do not build)
    solution_programs: dict[AssignmentKey, Program] = field(default_factory=dict)
    reference_seconds: dict[SceneKey, float | None] = field(default_factory=dict)
    # calibrate and design: the assignment as a candidate text says, one text per assignment at a time
    candidate_assignments: dict[AssignmentKey, CandidateParse] = field(default_factory=dict)
    design_programs: dict[AssignmentKey, DesignPrograms] = field(default_factory=dict)
    # robustness: the oracle's references
    oracle_references: dict[OracleKey, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    # the bench: its solutions built from their text as is, and its references (one assignment's at a time)
    bench_solutions: dict[AssignmentKey, Program] = field(default_factory=dict)
    bench_references: dict[BenchReferenceKey, BenchReference] = field(default_factory=dict)

    @property
    def renderer(self) -> Renderer:
        if self._renderer is None:
            from .gl import Renderer

            self._renderer = Renderer()
        return self._renderer
