"""``grader calibrate``: render the mistake corpus and show the margin each threshold sits in."""

HELP = "render the mistake corpus and print, per scene, the margin between correct variants and mistakes"
DESCRIPTION = """\
Grade every case of tests/corpus/<assignment>/ (correct variants and known mistakes)
against the reference images and print, per scene and per metric (SSIM and the
tolerance gate's failing-pixel fraction), the worst correct variant against the
best-scoring mistake: the margin each threshold must sit inside.

Flags a mistake no scene catches (the fix is a scene that shows it, not a looser
threshold) and, as REDUNDANT, a scene that catches no mistake at all; names the scenes
that alone catch a mistake and a smallest set of scenes found that catches them all.
Checks each scene's "tests" text against what the scene catches: every claim it makes
(tests/corpus/claims.yaml: words and the mistakes behind them) must be backed by a
mistake that fails that scene; a text that makes no claim the file lists, or a corpus
without the file, is named NOT CHECKED.
Reports the coverage: which lighting configurations the scenes show on their visible
pixels, measured from the scene data: the geometric ones for every assignment (light
behind the surface, grazing view, a point light very close, directional and point
lights, non-uniform scale, coarse and fine meshes) and the lighting model's own ones
where its model defines them (Blinn-Phong's light behind the object and sum clipped
above 1, Cook-Torrance's Fresnel rise; "not measured" elsewhere); a configuration no
scene shows is a HOLE (printed and in --json; it does not change the exit status).
With --write-mistakes, stores the renders of the hinted mistakes under
reference/mistakes/ for the diagnosis the grader adds to a failing scene's message.

exit status: 0 every correct variant passes every scene, every mistake is caught and
every scene text is true, 1 otherwise, 2 the corpus or an assignment could not be read."""


def configure(p):
    p.add_argument("--assignment", metavar="NAME", help="only this assignment")
    p.add_argument("--json", metavar="FILE", help="write the measurements and margins to FILE ('-': stdout)")
    p.add_argument("--corpus", metavar="DIR", default=None, help="the corpus folder (default tests/corpus)")
    p.add_argument("--write-mistakes", action="store_true",
                   help="store the hinted mistakes' renders under reference/mistakes/ (for the diagnosis)")


def run(args):
    from .command import run as _run

    return _run(args)
