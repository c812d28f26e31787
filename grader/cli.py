"""The ``grader`` command line: one thin verb module per user workflow (grader/<verb>/).

Only argparse is imported here; each verb imports what it needs when it runs, so
``grader --help`` and a student's ``grader check`` start fast.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import os
import sys
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING

from . import __version__

if TYPE_CHECKING:
    from .course import Course

# verb -> module with configure(parser) and run(args) -> exit status
VERBS = {
    "check": "grader.check",
    "watch": "grader.watch",
    "reference": "grader.reference",
    "grade": "grader.grade",
    "merge": "grader.merge",
    "export": "grader.export",
    "stress": "grader.stress",
    "calibrate": "grader.calibrate",
    "design": "grader.design",
    "bench": "grader.bench",
    "init": "grader.init",
}

EXIT_USAGE = 2
COURSE_HELP = ("the course folder to work on (docs/assignments.md, \"A course folder\"); default: GRADER_HOME, "
               "else the grader's own folder (this repository, or the bundle it was exported in)")


def course_help(course: Course, given_as: str) -> str:
    """The help texts' last lines: the course a verb would run on and its assignments (names only: the
    files are listed, never parsed, and nothing starts GL)."""
    problem = course.problem(given_as)
    if problem:
        return f"course: {problem}"
    names = ", ".join(course.names())
    return f"course: {given_as}{course.home}\n" + textwrap.fill(
        f"its assignments (--assignment NAME): {names}", width=79, subsequent_indent="  ")


def build_parser(course_words: str | None = None) -> argparse.ArgumentParser:
    """The parser; ``course_words`` (course_help's): the course in use, shown at the end of every help
    text but init's and merge's, which need none."""
    parser = argparse.ArgumentParser(
        prog="grader",
        description=textwrap.fill(
            "Grade GLSL shaders against reference renders: the assignments of a course folder (--course DIR, or "
            "GRADER_HOME=DIR; by default the lighting course of the grader's repository).", width=79),
        epilog=textwrap.fill(
            "grader VERB --help describes a verb's flags and exit status. In the grader's repository: "
            "docs/cli.md (every verb, exit statuses, environment), docs/architecture.md (the --json "
            "result document), docs/assignments.md (writing a course).", width=79)
        + (f"\n\n{course_words}" if course_words else ""),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"grader {__version__}")
    parser.add_argument("--course", metavar="DIR", default=None, help=COURSE_HELP)
    sub = parser.add_subparsers(dest="verb", metavar="VERB")
    for verb, module in VERBS.items():
        # a verb's work is grader/<verb>/command.py: a student bundle leaves out the instructor's that import the
        # oracle (calibrate, design: grader/export/command.py INSTRUCTOR_ONLY), so it offers the others
        if importlib.util.find_spec(f"{module}.command") is None:
            continue
        mod = importlib.import_module(module)
        p = sub.add_parser(verb, help=mod.HELP, description=mod.DESCRIPTION,
                           epilog=course_words if getattr(mod, "NEEDS_COURSE", True) else None,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        mod.configure(p)
        # also after the verb (grader check --course DIR PATH); given before it, this default leaves it alone
        p.add_argument("--course", metavar="DIR", default=argparse.SUPPRESS, help=COURSE_HELP)
        p.set_defaults(_module=module)
    return parser


def main(argv=None) -> int:
    """Run one verb. No traceback ever reaches the user: a reader that goes away (``| head``) ends the
    output quietly while the verb finishes with its real exit status; a reported error (a course's or
    a user's file) is its message; anything else is the grader's fault, in one line naming a log file."""
    from .errors import PipeSafeStream

    stdout, stderr = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = PipeSafeStream(stdout), PipeSafeStream(stderr)
    try:
        return _run_verb(argv)
    finally:
        sys.stdout, sys.stderr = stdout, stderr


def resolve_course(given: str | None) -> tuple[Course, str]:
    """The course a verb runs on, and how it was named (for a message): ``--course DIR``, else
    ``GRADER_HOME``, else the grader's own folder. The one place that reads GRADER_HOME."""
    from .course import Course

    if given:
        return Course(Path(given)), "--course "
    home = os.environ.get("GRADER_HOME")
    if home:
        return Course(Path(home)), "GRADER_HOME="
    return Course.builtin(), "the grader's folder "


def _help_course(argv: list[str]) -> str | None:
    """course_help of the course ``--course`` (before or after the verb) or GRADER_HOME names, when
    ``argv`` asks for a help text; else None (the course is then resolved once, after parsing)."""
    if not any(a in ("-h", "--help") for a in argv):
        return None
    pre = argparse.ArgumentParser(prog="grader", add_help=False, allow_abbrev=False)
    pre.add_argument("--course", default=None)
    known, _ = pre.parse_known_args(argv)
    return course_help(*resolve_course(known.course))


def _run_verb(argv) -> int:
    from .errors import ReportedError, report_internal_error

    argv = sys.argv[1:] if argv is None else [str(a) for a in argv]
    parser = build_parser(_help_course(argv))
    args = parser.parse_args(argv)
    if not getattr(args, "_module", None):
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    module = importlib.import_module(args._module)
    args.course, given_as = resolve_course(args.course)
    if getattr(module, "NEEDS_COURSE", True):  # a mistyped --course or GRADER_HOME stops here, before any write
        problem = args.course.problem(given_as)
        if problem:
            print(f"grader: {problem}", file=sys.stderr)
            return EXIT_USAGE
    try:
        return int(module.run(args) or 0)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except ReportedError as exc:
        print(f"grader: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except Exception:  # the grader's own failure: one line, the traceback in a log
        report_internal_error(f"grader {args.verb}")
        return EXIT_USAGE
