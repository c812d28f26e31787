"""Grade one submission folder through an isolated worker and assemble the result document.

Shared by ``grader check`` and ``grader grade``, so a student sees exactly the outcome a
TA's batch run records.
"""

from __future__ import annotations

import platform
from dataclasses import dataclass, field
from pathlib import Path

from . import __version__
from .grading import failed_before_rendering
from .paths import ASSIGNMENTS_DIR, IMAGES_DIR, SOLUTIONS_DIR
from .sandbox import DEFAULT_TIMEOUT_S, Worker
from .scene import SceneError, assignment_names, load_assignment
from .submission import locate, read_sources


@dataclass
class Options:
    timeout: float = DEFAULT_TIMEOUT_S
    keep_images: bool = False
    assignments_dir: Path = ASSIGNMENTS_DIR
    images_dir: Path = IMAGES_DIR
    solutions_dir: Path = SOLUTIONS_DIR


@dataclass
class Graded:
    document: dict
    images: dict = field(default_factory=dict)  # assignment -> scene -> SceneImages
    unavailable: str = ""  # no GL context could be opened: the message to show


def new_document(renderer: str = "") -> dict:
    return {"grader_version": __version__, "renderer": renderer, "python": platform.python_version(),
            "assignments": []}


def _failure_doc(assignment, status: str, message: str) -> dict:
    return failed_before_rendering(assignment, status, [message], why=f"not rendered: {message}")


def explain_failure(result, assignment_name: str) -> tuple[str, str]:
    """(status, message) for a job that did not return: a crash or a timeout, in words."""
    stage = result.stage or "starting"
    if result.status == "timed_out":
        where = "compiling the shaders" if stage == "compiling" else stage
        return "timed_out", (f"{result.detail} while {where}: the grader stopped it (an endless loop, or a "
                             f"shader too large for the compiler?)")
    if result.status == "crashed":
        if stage == "compiling":
            return "crashed", f"the shader compiler crashed ({result.detail}) on this program"
        return "crashed", f"the renderer crashed ({result.detail}) while {stage}"
    return "crashed", f"internal grader error while {stage}: {result.detail.splitlines()[0] if result.detail else ''}"


def grade_entries(worker: Worker, entries, options: Options, document: dict) -> Graded:
    graded = Graded(document)
    for entry in entries:
        sources = read_sources(entry)
        result = worker.call("grader.jobs.grade", timeout=options.timeout, assignment=entry.assignment,
                             sources=sources, keep_images=options.keep_images,
                             assignments_dir=options.assignments_dir, images_dir=options.images_dir,
                             solutions_dir=options.solutions_dir)
        if result.status == "ok":
            doc = result.value["doc"]
            document["renderer"] = result.value["renderer"]
            if options.keep_images:
                graded.images[entry.assignment] = result.value["images"]
        elif result.status == "unavailable":
            graded.unavailable = result.detail
            doc = _failure_doc(load_assignment(entry.assignment, options.assignments_dir), "error", result.detail)
        else:  # the worker never returned: the parent builds the document from the YAML itself
            status, message = explain_failure(result, entry.assignment)
            doc = _failure_doc(load_assignment(entry.assignment, options.assignments_dir), status, message)
            doc["stage"] = result.stage or "starting"  # where it crashed or hung (grade retries a slow render)
        doc["seconds"] = round(result.seconds, 3)
        document["assignments"].append(doc)
        if graded.unavailable:
            break
    if not document["renderer"] and not graded.unavailable and entries:
        # every job crashed or hung: ask a fresh worker, so the document still names the driver
        info = worker.call("grader.jobs.renderer_info", timeout=60)
        if info.status == "ok":
            document["renderer"] = info.value
    return graded


def grade_folder(path: Path, only: str | None = None, options: Options | None = None,
                 worker: Worker | None = None) -> Graded:
    """Grade a submission folder. Raises SubmissionError or SceneError when nothing can be graded."""
    options = options or Options()
    entries = locate(Path(path), assignment_names(options.assignments_dir), only)
    document = new_document()
    own = worker is None
    worker = worker or Worker()
    try:
        return grade_entries(worker, entries, options, document)
    finally:
        if own:
            worker.close()


def totals(document: dict) -> tuple[float, float]:
    return (sum(a["score"] for a in document["assignments"]), sum(a["max_score"] for a in document["assignments"]))


__all__ = ["Options", "Graded", "grade_folder", "grade_entries", "new_document", "totals", "SceneError"]
