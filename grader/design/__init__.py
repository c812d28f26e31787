"""``grader design``: search scene parameters for scenes that catch every corpus mistake with the largest margin."""

HELP = "search scene parameters for scenes that catch every corpus mistake with the largest weakest margin"
DESCRIPTION = """\
Draw --budget candidate scenes from the assignment's own ranges (its meshes, fields of
view, framing, light and material values, non-uniform scales and per-scene uniforms;
lights from every direction, of every kind the assignment can show; the optional
design: key of the assignment gives any range explicitly, docs/assignments.md), render
each small with the reference solution and every case of the corpus (known mistakes and
correct variants), and keep those every correct variant passes with margin. Of these it
picks a greedy cover: the fewest scenes that catch every mistake at the largest weakest
margin (the weakest mistake's failing fraction at its strongest scene, as grader
calibrate reports it). The chosen scenes are confirmed at their own resolution, then
graded with the assignment's own scenes for comparison, and written as YAML to paste
under the assignment's scenes:, with each scene's per-mistake margins and coverage as
comments (docs/performance.md has what a run costs).

exit status: 0 the designed scenes catch every mistake and every correct variant passes
them, 1 some mistake is caught by no candidate (the scenes for the others are written),
2 the assignment or its corpus could not be read, or nothing could be rendered."""


DEFAULT_BUDGET = 160  # candidates: docs/performance.md, "grader design", has the measurements behind it


def configure(p):
    p.add_argument("--assignment", metavar="NAME", required=True, help="the assignment to design scenes for")
    p.add_argument("--budget", metavar="N", type=_positive, default=DEFAULT_BUDGET,
                   help=f"how many candidate scenes to evaluate (default {DEFAULT_BUDGET}); more candidates, "
                        f"larger margins, longer runs")
    p.add_argument("--out", metavar="FILE", help="write the scenes' YAML to FILE (default: stdout, the report on stderr)")
    p.add_argument("--seed", metavar="S", type=int, default=0, help="the random draw of candidates (default 0)")
    p.add_argument("--corpus", metavar="DIR", default=None, help="the corpus folder (default: the course's)")


def _positive(text):
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError("expected at least 1")
    return value


def run(args):
    from .command import run as _run

    return _run(args)
