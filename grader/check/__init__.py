"""``grader check PATH``: a student's (or CI's) verdict on one submission folder."""

HELP = "grade one submission folder and print a verdict per scene"
DESCRIPTION = """\
Grade one submission: PATH holds one folder per assignment of the course (listed at the end;
--course DIR or GRADER_HOME names another course), each with shader.vert and shader.frag, or the
two names the assignment's files: key gives (one wrapping folder, e.g. an unzipped my-shaders/,
is looked through); an absent assignment is graded "not submitted", 0 points.
With --assignment NAME, PATH may hold the assignment's two shaders itself.

Each scene's render has a time limit: max(0.5 s, 100 x the reference solution's own render
time, measured at that moment in the same worker); an overrun is retried once and costs only
that scene.

exit status: 0 every assignment passed, 1 at least one did not (wrong images, compile
errors, missing files, crashes, timeouts, not submitted), 2 nothing could be graded (no
such folder, unknown assignment, no OpenGL context).

The --json document: docs/architecture.md, "The result document"; the --report page:
docs/report.md; the platforms' files: docs/batch-grading.md."""


def configure(p):
    p.add_argument("path", metavar="PATH", help="submission folder")
    p.add_argument("--assignment", metavar="NAME", help="grade only this assignment")
    p.add_argument("--json", metavar="FILE", help="write the result document to FILE ('-': stdout)")
    p.add_argument("--timeout", type=float, default=None, metavar="S",
                   help="wall-clock limit in seconds for compiling, and for each grading call as a whole "
                        "(default 30); scene renders have their own limits")
    p.add_argument("--worker-per-assignment", action="store_true",
                   help="a fresh grading worker for each assignment: memory peaks at one assignment's instead of "
                        "adding up (under a platform's memory limit; measured: 0.27 against 0.83 GB for five "
                        "failing assignments), for 0.5-1 s more per assignment")
    p.add_argument("--gradescope", metavar="FILE", help="also write Gradescope's results.json to FILE")
    p.add_argument("--prairielearn", metavar="FILE", help="also write PrairieLearn's results.json (with images)")
    p.add_argument("--junit", metavar="FILE", help="also write JUnit XML (one testsuite per assignment) for CI")
    p.add_argument("--report", metavar="DIR", help="also write an HTML report: DIR/index.html and the images it "
                   "shows (your render, the reference, where they differ); open it in any browser")
    p.add_argument("--view", choices=["student", "instructor"], default=None,
                   help="student: hidden scenes show only their name and totals cover the visible scenes (the "
                        "default in a student bundle); "
                        "instructor: everything (the default in the course repository)")
    p.add_argument("--release-hidden", action="store_true",
                   help="the instructor's release of the hidden scenes: the student view and the Gradescope and "
                        "PrairieLearn files show them and count their points (without it those files' scores, and "
                        "everything a student sees, cover the visible scenes only)")


def run(args):
    from .command import run as _run

    return _run(args)
