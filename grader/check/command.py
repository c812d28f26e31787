"""The check verb's work: grade, print the table, write the requested files, pick the exit status."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ..atomic import write_text
from ..runner import Options, grade_folder, new_document
from ..scene import SceneError
from ..submission import SubmissionError
from ..terminal import print_table

EXIT_PASSED, EXIT_FAILED, EXIT_UNUSABLE = 0, 1, 2


def write_json(document: dict, target: str) -> None:
    text = json.dumps(document, indent=2, sort_keys=False) + "\n"
    if target == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
    else:
        write_text(Path(target), text)


def exit_status(document: dict) -> int:
    if document.get("errors") or not document["assignments"]:
        return EXIT_UNUSABLE
    return EXIT_PASSED if all(a["passed"] for a in document["assignments"]) else EXIT_FAILED


def run(args) -> int:
    out = sys.stderr if args.json == "-" else sys.stdout
    options = Options()
    if args.timeout:
        options.timeout = args.timeout
    path = Path(args.path)
    try:
        graded = grade_folder(path, args.assignment, options)
    except (SubmissionError, SceneError) as exc:
        print(f"grader: {exc}", file=sys.stderr)
        document = new_document()
        document["errors"] = [str(exc)]
        if args.json and path.exists():
            write_json(document, args.json)
        return EXIT_UNUSABLE
    document = graded.document
    if graded.unavailable:
        document["errors"] = [graded.unavailable]
        print(f"grader: {graded.unavailable}", file=sys.stderr)
    else:
        print_table(document, out)
    if args.json:
        write_json(document, args.json)
    return exit_status(document)
