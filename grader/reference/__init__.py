"""``grader reference build|verify``: regenerate or check the stored reference images."""

HELP = "build or verify the reference images (and regenerate the handouts)"
DESCRIPTION = """\
build   render every scene with reference/solutions/<assignment>/, write
        reference/images/<assignment>/<scene>.png (RGBA: alpha is coverage), the manifest
        (renderer, package versions, hashes of scene + solution) and the handouts
        assignments/<assignment>.md generated from the same YAML the grader reads.
verify  render afresh and compare with the stored images: exit 0 when every image is
        current (hashes match) and the fresh render passes the scene's own rule against
        it; prints the largest difference in 1/255 per scene.

build refuses an assignment whose reference must not be graded against (covers almost
nothing, holds NaN or Inf, or comes from a solution that leaves a declared uniform or
attribute unused): nothing of it is written (docs/assignments.md, "Reference safety").

exit status: 0 every reference written / every image current and passing, 1 an assignment
refused / an image stale, refused or different, 2 an unknown assignment or a YAML that
cannot be read."""


def configure(p):
    p.add_argument("action", choices=["build", "verify"])
    p.add_argument("--assignment", metavar="NAME", help="only this assignment")
    p.add_argument("--no-handouts", action="store_true", help="build: leave the handouts alone")


def run(args):
    from .command import run as _run

    return _run(args)
