"""Calibrate's coverage section: which lighting configurations an assignment's scenes show (grader/coverage.py),
measured from the scene data in this process and the reference solution's unclamped output in the worker."""

from __future__ import annotations

import dataclasses
import sys

from .. import coverage
from ..lighting import model as lighting_model
from .jobs import clipped_shares


def measure(worker, course, assignment, assignment_text: str | None = None, scenes=None) -> dict:
    """The coverage report of ``assignment`` (its scenes named in ``scenes``, all by default). The geometry
    is pure NumPy here; only the clipped sums need the solution's render, one worker job."""
    chosen = [s for s in assignment.scenes if scenes is None or s.name in scenes]
    result = worker.call(clipped_shares, timeout=300, course=course,
                         assignment=assignment.name,
                         assignment_text=assignment_text, scenes=None if scenes is None else list(scenes))
    clipped = result.value if result.status == "ok" else {}
    meshes, per_scene = {}, {}
    for scene in chosen:
        renders = []
        for r in scene.renders:
            key = r.mesh.key()
            if key not in meshes:
                meshes[key] = r.mesh.build()
            renders.append(coverage.scene_shares(r, meshes[key], clipped.get(r.label)))
        per_scene[scene.name] = renders
    subset = dataclasses.replace(assignment, scenes=tuple(chosen))
    report = coverage.assignment_coverage(subset, per_scene, lighting_model(assignment.lighting_model))
    if result.status != "ok":
        report["clipped_error"] = f"{result.status}: {result.detail}"[:300]
    return report


def _pct(x) -> str:
    return "  -  " if x is None else f"{100 * x:4.1f} %"


def print_coverage(report: dict, out=sys.stdout) -> None:
    print(f"  coverage (a scene shows a configuration on at least {report['shown_share']:g} x its max failing "
          f"fraction of its visible pixels):", file=out)
    for c in report["configurations"]:
        best = c["best"]
        where = (f"best {best['scene']} {_pct(best['share'])}" if best and best["share"] > 0 else
                 "not on one visible pixel" if best else "not measured")
        if c["not_applicable"]:
            print(f"    {'n/a ':5}{c['label']:50} {c['not_applicable']}", file=out)
        elif c["hole"]:
            print(f"    {'HOLE':5}{c['label']:50} no scene shows it ({where})", file=out)
        elif c["shown_by"]:
            names = ", ".join(c["shown_by"])
            print(f"    {'':5}{c['label']:50} {len(c['shown_by'])} scene{'s' if len(c['shown_by']) != 1 else ''}"
                  f" ({where}): {names}", file=out)
        else:
            print(f"    {'?':5}{c['label']:50} not measured", file=out)
    if report.get("clipped_error"):
        print(f"  coverage: the solution's unclamped output could not be measured ({report['clipped_error']})",
              file=out)
    if report["holes"]:
        print(f"  coverage holes: {', '.join(report['holes'])} (no scene shows them: a mistake that shows only "
              f"there passes every scene)", file=out)
