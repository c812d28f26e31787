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
    model = lighting_model(assignment.lighting_model)
    result = None
    if "clipped_sum" in coverage.measured(model):  # the solution's render is needed for nothing else
        result = worker.call(clipped_shares, timeout=300, course=course,
                             assignment=assignment.name, assignment_text=assignment_text,
                             scenes=None if scenes is None else list(scenes))
    clipped = result.value if result is not None and result.status == "ok" else {}
    meshes, per_scene = {}, {}
    for scene in chosen:
        renders = []
        for r in scene.renders:
            key = r.mesh.key()
            if key not in meshes:
                meshes[key] = r.mesh.build()
            renders.append(coverage.scene_shares(r, meshes[key], clipped.get(r.label), model))
        per_scene[scene.name] = renders
    subset = dataclasses.replace(assignment, scenes=tuple(chosen))
    report = coverage.assignment_coverage(subset, per_scene, model)
    if result is not None and result.status != "ok":
        report["clipped_error"] = f"{result.status}: {result.detail}"[:300]
    return report


def _pct(x) -> str:
    return "  -  " if x is None else f"{100 * x:4.1f} %"


def print_coverage(report: dict, out=sys.stdout) -> None:
    """The coverage section. Configurations are printed by their labels and scenes after the word "scene",
    so a scene named like a configuration (light_behind, close_light) is never read as one."""
    print(f"  coverage (a scene shows a configuration on at least {report['shown_share']:g} x its max failing "
          f"fraction of its visible pixels):", file=out)
    for c in report["configurations"]:
        best = c["best"]
        where = (f"best: scene {best['scene']}, {_pct(best['share'])}" if best and best["share"] > 0 else
                 "not on one visible pixel" if best else "not measured")
        if c.get("not_measured"):
            print(f"    {'':5}{c['label']:50} not measured: {c['not_measured']}", file=out)
        elif c["not_applicable"]:
            print(f"    {'n/a ':5}{c['label']:50} {c['not_applicable']}", file=out)
        elif c["hole"]:
            print(f"    {'HOLE':5}{c['label']:50} no scene shows it ({where})", file=out)
        elif c["shown_by"]:
            n = len(c["shown_by"])
            print(f"    {'':5}{c['label']:50} shown by {n} scene{'s' if n != 1 else ''} ({where}): "
                  f"{', '.join(c['shown_by'])}", file=out)
        else:
            print(f"    {'':5}{c['label']:50} not measured", file=out)
    if report.get("clipped_error"):
        print(f"  coverage: the solution's unclamped output could not be measured ({report['clipped_error']})",
              file=out)
    if report["holes"]:
        labels = {c["name"]: c["label"] for c in report["configurations"]}
        print(f"  coverage HOLES: {'; '.join(labels[h] for h in report['holes'])} (no scene shows them: a mistake "
              f"that shows only there passes every scene)", file=out)
