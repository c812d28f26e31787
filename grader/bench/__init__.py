"""``grader bench [--quick] --out DIR``: run time against error, scaling curves, what each skip saves."""

import argparse

HELP = "measure grading time against accuracy; write DIR/bench.csv, DIR/bench.png, DIR/summary.md"
DESCRIPTION = """\
Sweeps the render resolution (64x64 ... 1024x1024), MSAA (off, 4x) and the comparison
(ours against scikit-image's structural_similarity, object region against full frame,
Gaussian against uniform window). For each configuration: time per scene split into
compile, first draw, render, readback and compare (medians of repeated runs), and the
error two ways: the SSIM score's deviation from a 4x supersampled render, and the
verdict errors on the mistake corpus (tests/corpus: mistakes passed + correct variants
failed). Marks the Pareto front; checks the shipped default is on it.

Also: the full reference submission against a straightforward loop, scaling curves
(triangles, resolution, scenes, submissions with --jobs 1 and 2, each with its log-log
slope) and what each skip saves, measured with and without it.

Writes DIR/bench.csv (one row per configuration), DIR/bench.png, DIR/summary.md,
DIR/scaling.csv, DIR/skips.csv. --quick: fewer configurations and corpus cases (about
7 minutes on 2 cores). All rendering happens in sandboxed workers. Needs the bench extra
(scikit-image, matplotlib: pip install -e '.[bench]'), which grading never imports.
Figures and how they were measured: docs/performance.md.

exit status: 0 done (summary.md says which targets held), 2 the bench could not run (the
bench extra missing, no OpenGL context, a worker failed, DIR not writable)."""


def configure(p):
    p.add_argument("--out", metavar="DIR", required=True, help="where bench.csv, bench.png and summary.md go")
    p.add_argument("--quick", action="store_true", help="a smaller sweep (about 7 minutes on 2 cores)")
    p.add_argument("--corpus", metavar="DIR", default=None,
                   help="mistake corpus folder (default tests/corpus; absent: SSIM error only)")
    # a tiny sweep for the test suite: same code paths and files, seconds not minutes
    p.add_argument("--smoke", action="store_true", help=argparse.SUPPRESS)


def run(args):
    from .command import run as _run

    return _run(args)
