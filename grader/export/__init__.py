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
            /grader/run_prairielearn, the same files as the Gradescope bundle),
            DIR/questions/<assignment>/ (a question ready to copy: info.json naming --image,
            --topic and a uuid from the course id; question.html with the handout;
            tests/assignment and tests/release_hidden), DIR/infoCourse-additions.json (the
            topic and tags for infoCourse.json) and DIR/README.md (build and push the image).

Hidden scenes are secret until released: before it, the platforms' scores and everything a
student sees cover the visible scenes only. --release-hidden exports the released bundle
(Gradescope: upload it and regrade; PrairieLearn: or set the question's tests/release_hidden).

The platform bundles measure, at export, the peak memory of grading this course's template and
solutions as their entrypoint does (--no-measure-memory skips it; the README then says so).
They refuse while a reference is stale (run 'grader reference build' first) unless
--include-solutions, which lets the platform render stale references from the solutions.

exit status: 0 written, 2 refused (stale references, unknown assignment, a bad --image,
unwritable path)."""


def configure(p):
    p.add_argument("kind", choices=["student", "gradescope", "prairielearn"], help="which bundle")
    p.add_argument("--out", metavar="PATH", required=True,
                   help="folder, or a file ending in .zip (prairielearn: a folder)")
    p.add_argument("--assignment", metavar="NAME",
                   help="gradescope, prairielearn: grade only this assignment (one Gradescope assignment or "
                        "PrairieLearn question per lab); the submission may then hold its two shaders "
                        "(shader.vert and shader.frag, or the names the assignment's files: key gives) at its top")
    p.add_argument("--release-hidden", action="store_true",
                   help="gradescope, prairielearn: release the hidden scenes: their points count and students see "
                        "them (without it the scores and everything a student sees cover the visible scenes only; "
                        "release after the deadline: upload and regrade)")
    p.add_argument("--image", metavar="NAME",
                   help="prairielearn: the grading image every question's info.json names, as you push it "
                        "(default: shader-grader-<course id>:<version>)")
    p.add_argument("--topic", metavar="NAME", help="prairielearn: the questions' topic (default: Shading); "
                   "infoCourse-additions.json holds its entry for infoCourse.json")
    p.add_argument("--course-id", metavar="ID",
                   help="prairielearn: the course's identity the question uuids derive from (default: derived from "
                        "the assignment names, printed in the README: pass it from then on to keep the uuids)")
    p.add_argument("--no-measure-memory", action="store_true",
                   help="gradescope, prairielearn: skip measuring the peak memory of grading this course (the "
                        "README then says it was not measured)")
    p.add_argument("--include-solutions", action="store_true",
                   help="gradescope, prairielearn: allow stale references, rendered there from the solutions "
                        "(the solutions are always shipped: setup.sh's reference verify and the time limits "
                        "need them)")


def run(args):
    from .command import run as _run

    return _run(args)
