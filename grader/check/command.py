"""The check verb's work: grade, print the table, write the requested files, pick the exit status."""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

from ..atomic import write_json
from ..errors import report_internal_error
from ..result import Message, SubmissionResult, student_view
from ..runner import Options, grade_folder, new_result
from ..course.yamlcheck import SceneError
from ..submission import SubmissionError
from ..terminal import print_table

EXIT_PASSED, EXIT_FAILED, EXIT_UNUSABLE = 0, 1, 2


def exit_status(result: SubmissionResult) -> int:
    if result.errors or not result.assignments:
        return EXIT_UNUSABLE
    return EXIT_PASSED if all(a.passed for a in result.assignments) else EXIT_FAILED


def write_platform_files(args, document: SubmissionResult, images: dict | None = None) -> None:
    """--gradescope / --prairielearn / --junit: written whatever happened, so a platform always has a result."""
    from ..formats import gradescope, junit, prairielearn, shown_to_student

    student, released = view_of(args) == "student", released_of(args)
    for target, writer in ((getattr(args, "gradescope", None), lambda p: gradescope.write(document, p, released)),
                           (getattr(args, "prairielearn", None),
                            lambda p: prairielearn.write(document, p, images, released)),
                           (getattr(args, "junit", None),
                            lambda p: junit.write(shown_to_student(document, released) if student else document, p))):
        if target:
            try:
                writer(Path(target))
            except OSError as exc:
                print(f"grader: cannot write {target}: {exc.strerror}", file=sys.stderr)


def write_document(args, document: SubmissionResult) -> bool:
    """--json FILE (or -): False, said on stderr, when it cannot be written."""
    if not args.json:
        return True
    try:
        write_json(document.to_json(), args.json)
        return True
    except OSError as exc:
        print(f"grader: cannot write {args.json}: {exc.strerror or exc}", file=sys.stderr)
        return False


def write_html_report(args, document: SubmissionResult, images: dict | None = None):
    """--report DIR: the HTML report (hidden scenes: name and outcome only); its path, or None."""
    if not getattr(args, "report", None):
        return None
    from ..report import ReportError, write_report

    try:
        return write_report(Path(args.report), document, args.course, images, submission=Path(args.path))
    except ReportError as exc:
        print(f"grader: {exc}", file=sys.stderr)
        return None


def released_of(args) -> bool:
    """--release-hidden: the instructor has released the hidden scenes."""
    return bool(getattr(args, "release_hidden", False))


def view_of(args) -> str:
    from ..formats import default_view

    return getattr(args, "view", None) or default_view(args.course)


def run(args) -> int:
    out = sys.stderr if args.json == "-" else sys.stdout
    options = Options(args.course)
    options.keep_images = bool(getattr(args, "prairielearn", None) or getattr(args, "report", None))
    if args.timeout:
        options.timeout = args.timeout
    options.worker_per_assignment = bool(getattr(args, "worker_per_assignment", False))
    path = Path(args.path)
    if path.is_symlink() and path.is_dir():
        path = path.resolve()  # the folder named on the command line is the user's choice; links inside stay refused
    try:
        graded = grade_folder(path, args.assignment, options)
    except (SubmissionError, SceneError) as exc:
        print(f"grader: {exc}", file=sys.stderr)
        document = new_result()
        document.errors = [Message.error(str(exc))]
        if path.exists():
            write_document(args, document)
        write_platform_files(args, document)
        if path.exists():
            report = write_html_report(args, document)
            if report:
                print(f"report: {report}", file=sys.stderr)
        return EXIT_UNUSABLE
    document = graded.result
    if graded.unavailable:
        document.errors = [Message.error(graded.unavailable)]
    # the files first: a printer or a report that fails never loses the document or the platform's file
    write_platform_files(args, document, graded.images)
    if view_of(args) == "student":  # released: the hidden scenes shown in full, in the student's view
        document = replace(document, view="student") if released_of(args) else student_view(document)
    written = write_document(args, document)
    report, shown = None, True
    try:
        report = write_html_report(args, document, graded.images)  # as the view shows it: no hidden total
    except Exception:  # the grader's fault: said in one line; the table and the files still stand
        report_internal_error("writing the HTML report")
        shown = False
    if graded.unavailable:
        print(f"grader: {graded.unavailable}", file=sys.stderr)
        if report:
            print(f"report: {report}", file=sys.stderr)
    else:
        try:
            print_table(document, out, report=report, submission=path)
        except Exception:
            report_internal_error("printing the result table")
            shown = False
    return exit_status(document) if written and shown else EXIT_UNUSABLE
