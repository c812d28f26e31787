"""``grader watch PATH``: a student's loop: re-grade on every save, through one warm worker."""

HELP = "re-grade a submission on every save of its shaders (one warm worker; Ctrl-C stops)"
DESCRIPTION = """\
Grade PATH like `grader check`, then watch its shader files (shader.vert and shader.frag, or
the names the assignment's files: key gives) and
re-grade the assignment whose file was saved, in the same warm worker (no start-up per
save): the table is redrawn, --json FILE and --report DIR are rewritten. With --report,
the report is also served on http://127.0.0.1:PORT/ (a free port, printed at the start)
and an open page shows each re-grade in place. A compile error shows as soon as the
file is saved; a shader that crashes or hangs the worker is a graded failure, and a fresh
worker is started for the next save. Ctrl-C stops the watch and every process it started.

exit status: 0 stopped with Ctrl-C (or SIGTERM), 2 PATH cannot be watched (no such
folder, unknown assignment, no OpenGL context).

The --json document: docs/architecture.md, "The result document" (its "watch" field says
which save it answers); the report: docs/report.md, "Under grader watch"."""


def configure(p):
    p.add_argument("path", metavar="PATH", help="submission folder (as for grader check)")
    p.add_argument("--assignment", metavar="NAME", help="watch only this assignment")
    p.add_argument("--json", metavar="FILE", help="rewrite the result document to FILE after every re-grade")
    p.add_argument("--report", metavar="DIR", help="rewrite the HTML report in DIR after every re-grade, and serve "
                   "it on 127.0.0.1 so an open page shows each re-grade in place")
    p.add_argument("--timeout", type=float, default=None, metavar="S",
                   help="wall-clock limit per assignment in seconds (default 30)")


def run(args):
    from .command import run as _run

    return _run(args)
