"""``grader init DIR``: write a course skeleton an instructor edits into their own course."""

HELP = "write a new course folder (assignments, solution, template, corpus) to start from"
DESCRIPTION = """\
Write a course skeleton into DIR (which must not exist, or be empty): one example assignment
(per-fragment diffuse lighting, in the course's own GLSL names), its reference solution, a
student template, a small mistake corpus and a README for the instructor. Then point the
grader at it: grader --course DIR reference build (or GRADER_HOME=DIR grader reference build).

exit status: 0 written, 2 DIR is not empty or cannot be written (nothing is written then)."""

NEEDS_COURSE = False  # it makes one


def configure(p):
    p.add_argument("dir", metavar="DIR", help="the new course folder")


def run(args):
    from .command import run as _run

    return _run(args)
