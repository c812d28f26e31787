"""Job functions that run inside a sandbox worker (see grader.sandbox): the worker's side of the core."""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from . import compare as cmp
from . import glsl
from .draw import mesh_for, render_scene
from .grading import Outcome, SceneImages, Sources, fixed_function_state, grade_assignment, unused_declarations
from .result import AssignmentResult, Status
from .errors import ReportedError
from .gl import BuildError
from .refstore import ReferenceStore, UnusableReference, reference_label, reference_problems, solution_files
from .course import Course
from .course.model import Assignment, Scene, variant_names
from .timelimits import FACTOR, FLOOR_S, scene_limit

# the parent imports this module to name its jobs (worker.call(grade, ...)): what only a worker needs
# (its state's key types, the document cache) is imported where it is used
if TYPE_CHECKING:
    from .diagnosis import MistakeStore
    from .workerstate import WorkerState

REFERENCE_RUNS = 3  # the median of three renders: one stall does not move it


@dataclass
class GradeResult:
    """What :func:`grade` returns: the assignment's result, and what the report shows of it."""

    result: AssignmentResult
    renderer: str  # the worker's GL renderer
    images: dict[str, SceneImages] = field(default_factory=dict)  # render label -> images (keep_images only)
    cached: bool = False  # read from the graded-document cache (grader/cache.py), not graded afresh


def assignment_for(state: WorkerState, course: Course, name: str) -> Assignment:
    """The worker's parse of assignment ``name`` of ``course``, kept for the worker's life (a job's
    ``course=`` arrives as a fresh copy each call: its own cache is empty)."""
    from .workerstate import AssignmentKey

    key = AssignmentKey(course, name)
    if key not in state.assignments:
        state.assignments[key] = course.load(name)
    return state.assignments[key]


class SolutionError(ReportedError, RuntimeError):
    """A reference solution that cannot be read or built: the course's own files, said by file and line."""


def _shown(path: Path) -> str:
    """A course file as its maintainer finds it: relative to the working folder where it is inside it."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except (ValueError, OSError):
        return str(path)


def solution_program(renderer, course: Course, assignment, variant: str | None = None):
    """The reference solution built (the model's, or the accepted ``variant``'s), and what of the
    declared interface it leaves unused."""
    vertex_path, fragment_path = solution_files(course.solutions_dir, assignment.name, variant, assignment.files)
    which = f"the reference solution for {assignment.name}" + (f" (accepted variant {variant})" if variant else "")
    try:
        vertex = glsl.prepare_source(vertex_path.read_bytes(), _shown(vertex_path), assignment.interface.glsl)[0]
        fragment = glsl.prepare_source(fragment_path.read_bytes(), _shown(fragment_path),
                                       assignment.interface.glsl)[0]
        program = renderer.build(vertex, fragment)
    except OSError as exc:
        raise SolutionError(f"{which} cannot be read: {exc}") from None
    except glsl.SourceError as exc:
        raise SolutionError(f"{which}: {exc}") from None
    except BuildError as exc:
        raise SolutionError(f"{which} does not build: {exc.log}") from None
    fixed = fixed_function_state(program, assignment.interface, {"vertex": vertex, "fragment": fragment},
                                 {"vertex": _shown(vertex_path), "fragment": _shown(fragment_path)})
    if fixed:
        renderer.release(program)
        raise SolutionError(f"{which} reads fixed-function state: " + "; ".join(map(str, fixed)))
    return program, unused_declarations(program, assignment.interface)


def render_with_solution(renderer, course: Course, scene: Scene, assignment, built=None,
                         variant: str | None = None):
    """Render a scene with the reference solution (or an accepted ``variant``'s): (quantised image,
    coverage, raw frame, problems), where ``problems`` (refstore.reference_problems) say why the render
    must not be used as a reference. ``built``: a (program, unused) pair from :func:`solution_program`
    to reuse (the caller releases it)."""
    program, unused = built or solution_program(renderer, course, assignment, variant)
    try:
        frame = render_scene(renderer, program, scene)
    finally:
        if built is None:
            renderer.release(program)
    nonfinite = int((cmp.nonfinite_pixels(frame.color) & frame.coverage).sum())
    problems = reference_problems(scene, frame.coverage, nonfinite, unused)
    return cmp.quantize(frame.color), frame.coverage, frame, problems


def store_for(state: WorkerState, course: Course) -> ReferenceStore:
    """The course's reference store, one per worker: a stale reference is rendered from the solution."""
    if course not in state.stores:
        def render(scene, variant=None):
            a = assignment_for(state, course, scene.assignment)
            image, coverage, _, problems = render_with_solution(state.renderer, course, scene, a, variant=variant)
            if problems:
                raise UnusableReference(f"the reference of {reference_label(scene, variant)} is unusable: "
                                        f"{'; '.join(problems)}")
            return image, coverage

        state.stores[course] = ReferenceStore(course.images_dir, course.solutions_dir, render,
                                              lambda name: assignment_for(state, course, name).files)
    return state.stores[course]


def mistake_store(state: WorkerState, course: Course) -> MistakeStore:
    from .diagnosis import MistakeStore

    if course not in state.mistake_stores:
        state.mistake_stores[course] = MistakeStore(course.mistakes_dir)
    return state.mistake_stores[course]


def diagnosis_for(state, course: Course, assignment: str | None = None, sources: Sources | None = None):
    """The hint for a failing scene: a grader.result.Hint or None. One store per worker, read scene by
    scene as they fail; an unchanged starter template gets the template's hint in every scene."""
    from .diagnosis import hint

    store = mistake_store(state, course)
    try:
        template = store.template_match(assignment, sources) if sources is not None and assignment else None
    except Exception:
        template = None

    def diagnose(scene, image, coverage, failing_fraction):
        try:
            match = template or store.match(scene, image, coverage, failing_fraction)
        except Exception:  # a hint is a courtesy: it must never cost the student the verdict
            return None
        return hint(match) if match else None

    return diagnose


def description_for(state, course: Course):
    """What a failing render no known mistake matches shows (grader/appearance.py), from the region maps
    stored beside the mistake renders: [grader.result.Shown], empty where nothing can be said."""
    store = mistake_store(state, course)

    def describe(scene, image, coverage, reference, reference_coverage):
        try:
            return store.shows(scene, image, coverage, reference, reference_coverage)
        except Exception:  # like a hint, a courtesy: it must never cost the student the verdict
            return []

    return describe


def grade(state, progress, course: Course, assignment: str, sources: Sources, keep_images: bool = False,
          skip=(), measured: bool = False, floor_s: float | None = None, factor: float | None = None) -> GradeResult:
    """Grade one assignment; ``skip``, ``measured``, ``floor_s`` and ``factor`` are the scene time
    limits' (grader/pacing.py: the parent leaves out the scenes it already has; :class:`SceneWatch`)."""
    from .cache import DocCache, enabled as cache_enabled, grading_key

    a = assignment_for(state, course, assignment)
    store = store_for(state, course)
    watch = SceneWatch(state, progress, course, a, skip, measured, FLOOR_S if floor_s is None else floor_s,
                       FACTOR if factor is None else factor)
    cache, key = None, None
    if not keep_images and cache_enabled() and not skip and not measured:  # a rerun of unchanged work is free (grader/cache.py)
        if state.doc_cache is None:
            state.doc_cache = DocCache()
        cache = state.doc_cache
        mistakes = mistake_store(state, course)  # the hints depend on the known-mistake store too
        key = grading_key(a, sources, store, state.renderer.renderer,
                          mistakes.digest if mistakes.manifest else "")
        doc = cache.get(key)
        if doc is not None:
            return GradeResult(AssignmentResult.from_json(doc), state.renderer.renderer, cached=True)
    outcome: Outcome = grade_assignment(state.renderer, a, sources, store, keep_images=keep_images, progress=progress,
                                        diagnose=diagnosis_for(state, course, a.name, sources),
                                        describe=description_for(state, course), watch=watch)
    # a scene whose stored reference is out of date says so, whichever references this worker had
    # rendered before: the same submission gets the same document (test_determinism)
    solutions = (None, *variant_names(a))
    scenes = {s.name: s for s in a.scenes}
    for result in outcome.result.scenes:
        scene = scenes.get(result.name)
        if scene is not None and result.rendered and \
                any(store.renders_afresh(r, v) for r in scene.renders for v in solutions):
            result.stale_reference = True
    if cache is not None and outcome.result.status is not Status.TIMED_OUT:
        cache.put(key, outcome.result.to_json())
    return GradeResult(outcome.result, state.renderer.renderer, outcome.images)


# --- scene time limits, the worker's side (the rule: grader/timelimits.py; the parent's: grader/pacing.py) ---

def reference_seconds(state: WorkerState, course: Course, assignment: Assignment, scene: Scene) -> float | None:
    """The reference solution's render time for ``scene`` in this worker (median of three), or
    None where the solutions are not shipped. Cached per worker: a measuring worker is fresh."""
    from .workerstate import AssignmentKey, SceneKey

    key = SceneKey(course, scene.assignment, scene.name)
    if key in state.reference_seconds:
        return state.reference_seconds[key]
    program_key = AssignmentKey(course, scene.assignment)
    if program_key not in state.solution_programs:
        if not (course.solutions_dir / scene.assignment).is_dir():
            state.reference_seconds[key] = None
            return None
        try:
            state.solution_programs[program_key] = solution_program(state.renderer, course, assignment)[0]
        except RuntimeError:  # an unreadable or broken solution: the limit cannot follow from it
            state.reference_seconds[key] = None
            return None
    program = state.solution_programs[program_key]
    mesh_for(scene)  # built before the clock starts, as the student's render finds it
    runs = []
    for _ in range(REFERENCE_RUNS):
        t0 = time.perf_counter()
        render_scene(state.renderer, program, scene)
        runs.append(time.perf_counter() - t0)
    seconds = statistics.median(runs)
    state.reference_seconds[key] = seconds
    return seconds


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


def renderer_info(state, progress) -> str:
    return state.renderer.renderer


def warm(state, progress, course: Course, assignments, hints: bool = False) -> str:
    """Open the context, build the meshes and load the references before the first student, so a
    student's wall-clock budget is not spent on the worker's cold start (grader grade).

    ``hints``: also load the known-mistake renders behind the hints (about 20 ms a scene) and the
    accepted variants' references with their SSIM moments, which a worker otherwise loads on a
    scene's first failure: grader watch's first failing save is then as fast as the later ones."""
    renderer = state.renderer.renderer
    store = store_for(state, course)
    for name in assignments:
        a = assignment_for(state, course, name)
        for scene in (r for s in a.scenes for r in s.renders):
            progress(f"preparing scene {name}/{scene.label}")
            mesh_for(scene)
            try:
                store.get(scene)  # otherwise the variants' references are loaded on a scene's first mismatch
                if hints:
                    store.stats(scene)
                    mistake_store(state, course).candidates(scene)
                    for variant in variant_names(a):  # what a failing scene compares next (grading.best_variant)
                        if not store.same_as_model(scene, variant):
                            store.stats(scene, variant)
            except LookupError:
                pass  # graded as "no reference" per scene, as in a check
    return renderer
