"""``grader export student|gradescope --out PATH``: bundles for the student and for Gradescope."""

HELP = "bundle the grader for students (self-check) or as a Gradescope autograder"
DESCRIPTION = """\
student     what a student needs to self-check with 'grader check': the package, the
            assignments (YAML, handouts, models), the reference images of the visible
            scenes and student_template/. Never the solutions, never the hidden scenes'
            references: check grades the visible scenes and reports the hidden ones as
            "graded by your instructor". --out DIR, or a path ending in .zip.
gradescope  an autograder.zip for Gradescope: setup.sh (Mesa's EGL libraries, the package
            with pinned dependencies), run_autograder (grades /autograder/submission into
            /autograder/results/results.json), the package, the assignments and every
            reference image (hidden ones included: this is the instructor's side). The
            solutions are left out: the export refuses while a reference is stale (run
            'grader reference build' first) unless --include-solutions.

exit status: 0 written, 2 refused (stale references, unknown assignment, unwritable path)."""


def configure(p):
    p.add_argument("kind", choices=["student", "gradescope"], help="which bundle")
    p.add_argument("--out", metavar="PATH", required=True, help="folder, or a file ending in .zip")
    p.add_argument("--assignment", metavar="NAME",
                   help="gradescope: grade only this assignment (one Gradescope assignment per lab); the "
                        "submission may then hold shader.vert and shader.frag at its top")
    p.add_argument("--include-solutions", action="store_true",
                   help="gradescope: ship reference/solutions so stale references can be rendered there")


def run(args):
    from .command import run as _run

    return _run(args)
