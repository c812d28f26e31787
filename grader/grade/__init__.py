"""``grader grade SUBMISSIONS --out DIR``: a whole class, isolated and resumable, into a gradebook."""

HELP = "grade a folder (or .zip) of student submissions into DIR/grades.csv"
DESCRIPTION = """\
SUBMISSIONS holds one folder per student (the folder name is the student id), each a
submission folder as 'grader check' takes it; or it is a .zip (or .tar.gz) of such a folder,
unpacked safely into DIR. Writes DIR/<student>/result.json (the 'grader check --json'
document plus the student's content hash) and DIR/grades.csv (student, one score column
per assignment, total, status, not_submitted; the row after the header, "Points Possible", holds
each assignment's maximum), every file atomically. An assignment a student did not submit scores 0
and is named in not_submitted.

Run it again with the same --out to resume: only students whose files, or the assignments'
data (YAML, models, reference images, solutions, grader version), changed, or whose result
is missing, are graded. A run killed at any moment (kill -9 included) resumes with no row
lost or doubled. Each assignment is graded in an isolated worker process (wall-clock
timeout, memory limit); a crash or a hang is that student's graded failure.

exit status: 0 the gradebook is complete, 1 some students could not be graded (the worker
could not start; rerun to retry them), 2 nothing could be graded (no such folder, refused
archive, unknown assignment, no OpenGL context, DIR in use by another run), 130 interrupted
(Ctrl-C: the results so far are kept and grades.csv lists them; rerun to finish)."""


def configure(p):
    p.add_argument("submissions", metavar="SUBMISSIONS", help="folder of student folders, or a .zip of one")
    p.add_argument("--out", metavar="DIR", required=True, help="where results and grades.csv go (resumable)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes in parallel (default 1)")
    p.add_argument("--assignment", metavar="NAME", help="grade only this assignment")
    p.add_argument("--timeout", type=float, default=None, metavar="S",
                   help="wall-clock limit in seconds for compiling, and for each grading call as a whole "
                        "(default 30); scene renders have their own limits (docs/batch-grading.md)")
    p.add_argument("--force", action="store_true", help="regrade every student, even unchanged ones")
    p.add_argument("--shard", metavar="I/N",
                   help="grade only shard I of N (1-based): a deterministic 1/N of the class, by a hash of each "
                        "student's folder name; each shard writes its own --out DIR (with shard.json), and "
                        "'grader merge DIR... --out DIR' builds the one gradebook")


def run(args):
    from .command import run as _run

    return _run(args)
