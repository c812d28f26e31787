"""``grader stress PATH --assignment NAME``: render a submission under adversarial conditions."""

HELP = "look for numerical fragility and undefined maths in one assignment's shaders"
DESCRIPTION = """\
Render one assignment of a submission under adversarial conditions derived from the
assignment's scenes: shininess 0, 0.5, 1, 1e3, 1e4 (Cook-Torrance: roughness 0.02 and 1,
metallic 0 and 1); grazing, back-lit and exactly-opposite
lights; a point light on the surface; the scene scaled by 1e-3 and 1e3; zero, tiny and huge
normals. Reports NaN/Inf pixels, values far outside [0, 1] before clamping, images that jump
under a 1e-5 change of a uniform or change with the scene's scale, and - through a strict
probe that recompiles the fragment shader - pow() of a negative base or 0^y with y <= 0,
normalize() of a zero vector and NaN arguments swallowed by max/min/clamp.

Findings are not graded: they name shader code that works on this machine's driver and may
not on another (docs/security.md).

exit status: 0 no findings, 1 findings, 2 nothing could be run (no such folder, unknown
assignment, missing files, a program that does not build, a crash or timeout)."""


def configure(p):
    p.add_argument("path", metavar="PATH", help="submission folder (or the assignment's folder itself)")
    p.add_argument("--assignment", metavar="NAME", required=True, help="the assignment to stress")
    p.add_argument("--json", metavar="FILE", help="write the findings to FILE ('-': stdout)")
    p.add_argument("--timeout", type=float, default=None, metavar="S",
                   help="wall-clock limit in seconds (default 120)")


def run(args):
    from .command import run as _run

    return _run(args)
