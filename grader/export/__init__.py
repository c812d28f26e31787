"""``grader export student|gradescope|prairielearn --out PATH``: bundles for students and for the platforms."""

HELP = "bundle the grader for students (self-check), as a Gradescope autograder or a PrairieLearn grader"
DESCRIPTION = """\
student     what a student needs to self-check with 'grader check': the package, the
            assignments (YAML, handouts, models), the reference images of the visible
            scenes and student_template/, with a README written for students. Never the
            solutions, never the hidden scenes' references: check grades the visible scenes
            and reports the hidden ones as "graded after the deadline". --out DIR, or a path
            ending in .zip; either pip-installs ('pip install DIR', 'pip install FILE.zip':
            its in-tree backend needs no download) and the installed grader carries the
            course, so every verb works from any folder.
gradescope  an autograder.zip for Gradescope: setup.sh (system-packages.txt, a venv with the
            pinned requirements.txt, then 'grader reference verify' so an image whose Mesa
            renders differently fails to build), run_autograder (grades /autograder/submission
            into /autograder/results/results.json), the package, the assignments, the
            solutions and every reference image (hidden ones included: this is the
            instructor's side), and a README with the Gradescope settings to use.
prairielearn
            --out DIR: DIR/image/ (a Dockerfile running the same setup.sh, the entrypoint
            /grader/run_prairielearn, the same files as the Gradescope bundle) and
            DIR/questions/<assignment>/ (an example question: info.json with
            externalGradingOptions, question.html, tests/assignment), DIR/README.md.

The platform bundles refuse while a reference is stale (run 'grader reference build' first)
unless --include-solutions, which lets the platform render stale references from the solutions.

exit status: 0 written, 2 refused (stale references, unknown assignment, unwritable path)."""


def configure(p):
    p.add_argument("kind", choices=["student", "gradescope", "prairielearn"], help="which bundle")
    p.add_argument("--out", metavar="PATH", required=True,
                   help="folder, or a file ending in .zip (prairielearn: a folder)")
    p.add_argument("--assignment", metavar="NAME",
                   help="gradescope, prairielearn: grade only this assignment (one Gradescope assignment or "
                        "PrairieLearn question per lab); the submission may then hold its two shaders "
                        "(shader.vert and shader.frag, or the names the assignment's files: key gives) at its top")
    p.add_argument("--include-solutions", action="store_true",
                   help="gradescope, prairielearn: allow stale references, rendered there from the solutions "
                        "(the solutions are always shipped: setup.sh's reference verify and the time limits "
                        "need them)")


def run(args):
    from .command import run as _run

    return _run(args)
