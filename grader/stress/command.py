"""The stress verb's work: read the submission at the edge, run the job in a worker, print findings."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from ..atomic import write_json
from ..runner import explain_failure
from ..sandbox import Worker
from ..course.yamlcheck import SceneError
from ..submission import SubmissionError, locate, read_sources
from .jobs import stress

EXIT_CLEAN, EXIT_FINDINGS, EXIT_UNUSABLE = 0, 1, 2
DEFAULT_TIMEOUT_S = 120.0  # six scenes x ~40 renders: 1.2-1.9 s measured (docs/security.md)


def stress_folder(path: Path, assignment: str, course, timeout: float = DEFAULT_TIMEOUT_S,
                  worker: Worker | None = None) -> dict:
    """The findings document for one assignment of a submission, against ``course`` (a grader.course.Course);
    ``errors`` set when nothing ran."""
    doc: dict[str, Any] = {"assignment": assignment, "findings": [], "errors": [], "warnings": [], "scenes": [],
                           "renderer": ""}
    try:
        entries = locate(Path(path), course.names(), assignment, files=course.shader_files)
    except (SubmissionError, SceneError) as exc:
        doc["errors"].append(str(exc))
        return doc
    sources = read_sources(entries[0])
    if sources.problems:
        doc["errors"] += sources.problems
        return doc
    own = worker is None
    worker = worker or Worker()
    try:
        result = worker.call(stress, timeout=timeout, course=course, assignment=assignment,
                             sources=sources)
    finally:
        if own:
            worker.close()
    if result.status == "ok" and result.value is not None:
        found = result.value
        doc.update(findings=[f.to_json() for f in found.findings], scenes=found.scenes, errors=found.errors,
                   renderer=found.renderer, warnings=found.warnings)
        doc["seconds"] = round(result.seconds, 3)
    elif result.status == "unavailable":
        doc["errors"].append(result.detail)
    else:
        doc["errors"].append(explain_failure(result, assignment)[1])
    return doc


def exit_status(doc: dict) -> int:
    if not doc["scenes"]:
        return EXIT_UNUSABLE
    return EXIT_FINDINGS if doc["findings"] else EXIT_CLEAN


def print_findings(doc: dict, out) -> None:
    """One line per kind of finding (the first scene that shows it); --json has every one."""
    groups: dict = {}
    for f in doc["findings"]:
        groups.setdefault((f["kind"], f.get("operation", "")), []).append(f)
    for (kind, _), found in groups.items():
        first = found[0]
        more = f" (and {len(found) - 1} more scene{'s' if len(found) > 2 else ''})" if len(found) > 1 else ""
        print(f"{first['scene']}: {kind}: {first['message']}{more}", file=out)
    for e in doc["errors"]:
        print(f"error: {e}", file=out)
    n = len(doc["findings"])
    if doc["scenes"]:
        print(f"{n} finding{'s' if n != 1 else ''} in {len(doc['scenes'])} adversarial scenes "
              f"({doc['renderer']})", file=out)


def run(args) -> int:
    out = sys.stderr if args.json == "-" else sys.stdout
    doc = stress_folder(Path(args.path), args.assignment, args.course, args.timeout or DEFAULT_TIMEOUT_S)
    print_findings(doc, out)
    if args.json:
        write_json(doc, args.json)
    return exit_status(doc)
