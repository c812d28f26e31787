"""Grade one submission folder through an isolated worker and assemble the result document.

Shared by ``grader check`` and ``grader grade``, so a student sees exactly the outcome a
TA's batch run records.
"""

from __future__ import annotations

import platform
from dataclasses import dataclass, field
from pathlib import Path

from . import __version__, jobs
from .errors import write_log
from .grading import failed_before_rendering
from .result import AssignmentResult, Message, ReasonKind, Status, SubmissionResult
from .pacing import grade_with_limits
from .timelimits import FACTOR, FLOOR_S, Limits
from .sandbox import DEFAULT_TIMEOUT_S, Worker
from .course import Course
from .course.yamlcheck import SceneError
from .submission import locate, needs, read_sources


@dataclass
class Options:
    course: Course  # what is graded against: its assignments, references, solutions and hints
    timeout: float = DEFAULT_TIMEOUT_S  # per call of the grading job: compiling, and the backstop of the rest
    keep_images: bool = False
    scene_floor_s: float = FLOOR_S  # scene time limits (grader/pacing.py)
    scene_factor: float = FACTOR
    # a fresh worker for each assignment: what a worker keeps (reference stats, hint renders) then
    # never adds up across assignments; the platform entrypoints set it (docs/batch-grading.md)
    worker_per_assignment: bool = False


@dataclass
class Graded:
    result: SubmissionResult
    images: dict = field(default_factory=dict)  # assignment -> render label -> SceneImages
    unavailable: str = ""  # no GL context could be opened, or no worker started: the message to show
    unavailable_kind: str = "no_opengl"  # no_opengl | worker (the document's infrastructure_error.kind)


def new_result(renderer: str = "") -> SubmissionResult:
    return SubmissionResult(__version__, renderer, platform.python_version())


def _failure(assignment, status: Status, message: str) -> AssignmentResult:
    return failed_before_rendering(assignment, status, [Message.error(message)], why=f"not rendered: {message}")


def explain_failure(result, assignment_name: str) -> tuple[Status, str]:
    """(status, message) for a job that did not return: a crash or a timeout, in words. ``result`` is
    the job's :class:`grader.sandbox.JobResult`, whose ``status`` is the job's (ok, timed_out, crashed,
    error, unavailable), not yet an assignment's."""
    stage = result.stage or "starting"
    if result.status == "timed_out":
        where = "compiling the shaders" if stage == "compiling" else stage
        return Status.TIMED_OUT, (f"{result.detail} while {where}: the grader stopped it (an endless loop, or a "
                                    f"shader too large for the compiler?)")
    if result.status == "crashed":
        if stage == "compiling":
            return Status.CRASHED, f"the shader compiler crashed ({result.detail}) on this program"
        return Status.CRASHED, f"the renderer crashed ({result.detail}) while {stage}"
    # the grader's own failure, not the student's (grader/formats: an infrastructure failure); its
    # traceback is kept in a log for whoever maintains the grader
    detail = result.detail.splitlines()[0] if result.detail else ""
    if result.status == "error" and result.reported:
        return Status.ERROR, f"{detail} (while {stage})"
    log = write_log(result.traceback or result.detail, f"grading {assignment_name}, {stage}")
    return Status.ERROR, f"internal grader error while {stage}: {detail}" + (f" (details: {log})" if log else "")


def grade_entries(worker: Worker, entries, options: Options, document: SubmissionResult) -> Graded:
    graded = Graded(document)
    for i, entry in enumerate(entries):
        if options.worker_per_assignment and i:
            worker.close()  # the next call starts a fresh one
        sources = read_sources(entry)
        assignment = options.course.load(entry.assignment)
        kwargs = dict(course=options.course, assignment=entry.assignment, sources=sources,
                      keep_images=options.keep_images)
        result, doc = grade_with_limits(worker, assignment, kwargs, options.timeout,
                                        Limits(options.scene_floor_s, options.scene_factor))
        if doc is not None:
            if result.status == "ok" and result.value is not None:
                document.renderer = result.value.renderer
                if options.keep_images:
                    graded.images[entry.assignment] = result.value.images
        elif result.status == "unavailable":
            graded.unavailable = result.detail
            doc = _failure(assignment, Status.ERROR, result.detail)
        else:  # the worker never returned: the parent builds the result from the YAML itself
            status, message = explain_failure(result, entry.assignment)
            doc = _failure(assignment, status, message)
            doc.stage = result.stage or "starting"  # where it crashed or hung
        doc.seconds = round(result.seconds, 3)
        document.assignments.append(doc)
        if graded.unavailable:
            break
    if not document.renderer and not graded.unavailable and entries:
        # every job crashed or hung: ask a fresh worker, so the result still names the driver
        info = worker.call(jobs.renderer_info, timeout=60)
        if info.status == "ok" and info.value is not None:
            document.renderer = info.value
    return graded


def grade_folder(path: Path, only: str | None, options: Options, worker: Worker | None = None) -> Graded:
    """Grade a submission folder against ``options.course``. Raises SubmissionError or SceneError when
    nothing can be graded."""
    known = options.course.names()
    entries = locate(Path(path), known, only, other_assignments(options, known), options.course.shader_files)
    document = new_result()
    own = worker is None
    worker = worker or Worker()
    try:
        graded = grade_entries(worker, entries, options, document)
    except RuntimeError as exc:  # the worker could not start: the grading machine's fault
        graded = Graded(document, unavailable=str(exc), unavailable_kind="worker")
    finally:
        if own:
            worker.close()
    if graded.unavailable:
        document.infrastructure_error = {"kind": graded.unavailable_kind, "message": graded.unavailable}
    elif only is None and len(known) > 1:
        add_not_submitted(document, known, options)
    return graded


def other_assignments(options: Options, known: list[str]) -> list[str]:
    """The course's assignments a one-assignment bundle does not grade (its BUNDLE.json lists them),
    so a student who uploads another lab's folder is told so."""
    import json

    try:
        marker = json.loads((options.course.home / "BUNDLE.json").read_text())
    except (OSError, ValueError):
        return []
    return [n for n in marker.get("course_assignments", []) if n not in known]


def add_not_submitted(document: SubmissionResult, known: list[str], options: Options) -> None:
    """Every assignment the submission lacks, as "not submitted" with 0 points, in the YAML order:
    missing work must not look complete (total 11/11 for a submission of one of four labs)."""
    graded = {a.name: a for a in document.assignments}
    out = []
    for name in known:
        if name in graded:
            out.append(graded[name])
            continue
        assignment = options.course.load(name)
        out.append(failed_before_rendering(
            assignment, Status.NOT_SUBMITTED,
            [Message.error(f"{Status.NOT_SUBMITTED.words} (expected a folder {name}/ with {needs(assignment.files)})")],
            why=Status.NOT_SUBMITTED.words, kind=ReasonKind.NOT_SUBMITTED))
    document.assignments = out


__all__ = ["Options", "Graded", "grade_folder", "grade_entries", "new_result", "SceneError", "add_not_submitted"]
