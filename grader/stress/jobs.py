"""Worker-side job of ``grader stress``: build the student's program (and its probed twin),
render every adversarial variant, and turn what the pixels show into findings.

Runs inside a :class:`grader.sandbox.Worker` like grading does: the student's program is
compiled and drawn only there.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import compare as cmp
from .. import glsl, ubprobe
from ..gl import BuildError
from ..draw import mesh_for, render_scene
from ..grading import Sources, build_program
from ..jobs import assignment_for
from ..result import Verdict
from ..rule import Rule
from . import scenes as sc

# A pixel is "far" outside [0, 1] when a channel is below -0.01 or above the scene's
# brightest possible value + 0.01: rounding in a correct shader stays within 1e-6 of both
# (measured: docs/security.md), and clamping hides anything beyond from the screen.
RANGE_MARGIN = 0.01
# A tiny (1e-5 relative) change of a uniform moves a continuous image by far less than
# 0.1 per channel; a step (cel bands, a step() highlight) flips only the pixels on its
# edge, well under 0.2 % of the object. More than that is a discontinuity.
JUMP = 0.1
JUMP_MIN_PIXELS = 4
JUMP_MIN_FRACTION = 0.002


@dataclass
class Finding:
    """What one adversarial render shows: its kind (nonfinite, out_of_range, discontinuity, scale_dependence,
    undefined_behaviour), a sentence, and the kind's own numbers (``extra``: pixels, extreme, uniform,
    operation, line, lines)."""

    scene: str
    kind: str
    message: str
    extra: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"scene": self.scene, "kind": self.kind, "message": self.message, **self.extra}


@dataclass
class StressResult:
    """What :func:`stress` returns for one submission of one assignment."""

    renderer: str
    findings: list[Finding] = field(default_factory=list)
    scenes: list[str] = field(default_factory=list)  # the adversarial scenes rendered
    errors: list[str] = field(default_factory=list)  # why nothing (or the probe) could run
    warnings: list[str] = field(default_factory=list)  # the build's warnings


def _finding(scene: str, kind: str, message: str, **extra) -> Finding:
    return Finding(scene, kind, message, extra)


def _render(renderer, program, scene, mesh_key=None, mesh=None):
    return render_scene(renderer, program, scene, mesh=mesh, mesh_key=mesh_key or None, msaa=0)


def pixel_findings(name: str, scene, frame) -> list[Finding]:
    """NaN/Inf and out-of-range pixels of one float render, inside its coverage."""
    out = []
    c, cov = frame.color, frame.coverage
    nonfinite = ~np.isfinite(c).all(axis=2) & cov
    n = int(nonfinite.sum())
    if n:
        out.append(_finding(name, "nonfinite", f"{n} pixel{'s' if n != 1 else ''} of the render are NaN or Inf",
                            pixels=n))
    finite = np.where(np.isfinite(c), c, 0.0)
    brightest = sc.brightest_possible(scene)
    low = (finite < -RANGE_MARGIN).any(axis=2) & cov
    high = ((finite > brightest + RANGE_MARGIN).any(axis=2) & cov) if brightest is not None else np.zeros_like(cov)
    for mask, what in ((low, "below 0"), (high, "above the brightest value the lighting model can give")):
        k = int(mask.sum())
        if k:
            vals = finite[mask]
            extreme = float(vals.min() if what == "below 0" else vals.max())
            out.append(_finding(name, "out_of_range",
                                f"{k} pixel{'s' if k != 1 else ''} are {what} before clamping (extreme {extreme:.3g}); "
                                f"the screen hides it, but sums of lights and other drivers do not", pixels=k,
                                extreme=extreme))
    return out


def continuity_findings(name: str, what: str, a, b) -> list[Finding]:
    both = a.coverage & b.coverage
    ca, cb = a.color, b.color
    finite = np.isfinite(ca).all(axis=2) & np.isfinite(cb).all(axis=2)
    diff = np.abs(np.where(np.isfinite(ca), ca, 0.0) - np.where(np.isfinite(cb), cb, 0.0)).max(axis=2)
    jumps = both & finite & (diff > JUMP)
    k, covered = int(jumps.sum()), int(both.sum())
    if k >= max(JUMP_MIN_PIXELS, JUMP_MIN_FRACTION * covered):
        return [_finding(name, "discontinuity",
                         f"changing {what} by a relative {sc.PERTURBATION:g} changes {k} pixel{'s' if k != 1 else ''} "
                         f"by more than {JUMP} (largest {float(diff[jumps].max()):.3f}): the result is not "
                         f"continuous in {what}", pixels=k, uniform=what)]
    return []


def scale_findings(name: str, base_scene, base_frame, frame) -> list[Finding]:
    result = cmp.compare(cmp.quantize(frame.color), frame.coverage, cmp.quantize(base_frame.color),
                         base_frame.coverage, base_scene.thresholds)
    verdict, reasons = Rule.of_thresholds(base_scene.thresholds).judge([result])  # one render, no partial credit
    if verdict is Verdict.PASS:
        return []
    why = "; ".join(r.text for r in reasons)
    return [_finding(name, "scale_dependence",
                     f"scaling the whole scene changes the image: {why} (the lighting model has no "
                     f"attenuation, so a correct shader renders the same picture at any scale)",
                     pixels=result.failing_count)]


def probe_findings(name: str, frame, filename: str = "shader.frag") -> list[Finding]:
    out = []
    for hit in ubprobe.decode(frame.color, frame.coverage):
        where = ""
        if hit.lines:
            where = " at " + ", ".join(f"{filename}:{line}" for line, _ in hit.lines[:3])
        out.append(_finding(name, "undefined_behaviour",
                            f"{hit.description}{where}: {hit.pixels} pixel{'s' if hit.pixels != 1 else ''}; "
                            f"this driver hides it, others may show NaN or black", operation=hit.operation,
                            pixels=hit.pixels, line=hit.lines[0][0] if hit.lines else None,
                            lines=[list(x) for x in hit.lines]))
    return out


def stress(state, progress, course, assignment: str, sources: Sources) -> StressResult:
    """Findings for one submission of one assignment of ``course``."""
    a = assignment_for(state, course, assignment)
    renderer = state.renderer
    progress("compiling")
    program, doc_or_warnings = build_program(renderer, a, sources)
    if program is None:
        return StressResult(renderer.renderer, errors=[e.text for e in doc_or_warnings.errors])
    assert sources.vertex is not None and sources.fragment is not None  # build_program refuses a missing file
    probed = None
    errors = []
    try:
        vertex_text, _ = glsl.prepare_source(sources.vertex, sources.vertex_name, a.interface.glsl)
        fragment_text, _ = glsl.prepare_source(sources.fragment, sources.fragment_name, a.interface.glsl)
        progress("compiling the probed shader")
        probed = renderer.build(vertex_text, ubprobe.instrument(fragment_text))
    except ubprobe.ProbeError as exc:
        errors.append(f"{sources.fragment_name}: the undefined-behaviour probe cannot instrument it: {exc}")
    except BuildError as exc:
        first = exc.log.strip().splitlines()[0][:200] if exc.log.strip() else "no log"
        errors.append(f"{sources.fragment_name}: the probed shader did not build ({first})")
    findings: list[Finding] = []
    names: list[str] = []
    try:
        for base_scene in a.scenes:
            if base_scene.hidden:
                continue  # hidden scenes stay secret until the deadline
            mesh = mesh_for(base_scene)
            base_frame = None
            for v in sc.variants(base_scene, mesh):
                name = v.scene.name
                progress(f"rendering {name}")
                names.append(name)
                frame = _render(renderer, program, v.scene, v.mesh_key or None, v.mesh)
                findings += pixel_findings(name, v.scene, frame)
                if v.kind == "base":
                    base_frame = frame
                if v.kind in ("base", "light"):
                    for what, other in sc.perturbed(v.scene):
                        findings += continuity_findings(name, what, frame, _render(renderer, program, other))
                elif v.kind == "scale":
                    findings += scale_findings(name, v.base, base_frame, frame)
                if probed is not None and v.probe:
                    findings += probe_findings(name, _render(renderer, probed, v.scene, v.mesh_key or None, v.mesh),
                                               sources.fragment_name)
    finally:
        renderer.release(program)
        if probed is not None:
            renderer.release(probed)
    return StressResult(renderer.renderer, findings, names, errors, [str(w) for w in doc_or_warnings])


def probe_build_messages(state, progress, vertex: str, fragment: str,
                         fragment_name: str = "shader.frag") -> list[glsl.Diagnostic]:
    """Build the probed twin of a program; the driver's messages on the student's lines ([] if it built),
    named as the student's fragment shader (``fragment_name``) is."""
    try:
        program = state.renderer.build(vertex, ubprobe.instrument(fragment))
    except BuildError as exc:
        return glsl.driver_messages(exc.log, fragment_name)
    state.renderer.release(program)
    return []
