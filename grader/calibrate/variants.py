"""Calibrate's section on accepted variants: where each differs from the model, and which correct
corpus cases needed it.

A variant no scene tells apart from the model changes no verdict yet (and costs nothing); a
variant that differs where no correct case of the corpus is written like it is UNTESTED. Both are
said. Pure: the stored references are compared in this process (no GL), the cases' per-scene
``variant`` comes from the worker's grading.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

from .. import compare as cmp
from ..refstore import MissingReference, ReferenceStore
from ..rule import Rule

if TYPE_CHECKING:
    from .scores import CaseScores


def measure(assignment, cases: dict[str, CaseScores], correct: set[str], store: ReferenceStore) -> list:
    """Per accepted variant: {"name", "description", "differs": {render label: failing fraction against the
    model's reference, where it fails the scene's rule}, "same": [labels where it passes], "matched_by":
    {correct case: [scenes that matched this variant]}, "missing": [labels without a reference]}; ``cases``: the
    corpus cases' scores (score_cases), ``correct`` the names of those expected to pass; ``store``: the course's
    stored references."""
    out = []
    for variant in assignment.variants:
        entry = {"name": variant.name, "description": variant.description, "differs": {}, "same": [],
                 "matched_by": {}, "missing": []}
        for scene in (r for s in assignment.scenes for r in s.renders):
            try:
                model, model_cov = store.get(scene)
                image, coverage = store.get(scene, variant.name)
            except MissingReference:
                entry["missing"].append(scene.label)
                continue
            result = cmp.compare(image, coverage, model, model_cov, scene.thresholds)
            if Rule.of(scene).passes(result):
                entry["same"].append(scene.label)
            else:
                entry["differs"][scene.label] = round(result.failing_fraction, 6)
        for case, scores in sorted(cases.items()):
            scenes = [n for n, s in scores.scenes.items() if s.variant == variant.name and s.passed]
            if scenes and case in correct:
                entry["matched_by"][case] = scenes
        out.append(entry)
    return out


def print_variants(report: list, correct: set, out=sys.stdout) -> None:
    if not report:
        return
    print("  accepted variants (each variant's reference against the model's, under each scene's rule):", file=out)
    for v in report:
        if v["differs"]:
            where = ", ".join(f"{label} ({100 * f:.2f} %)" for label, f in v["differs"].items())
            print(f"    {v['name']}: differs from the model in {where}; the same in {len(v['same'])} other "
                  f"render(s)", file=out)
        else:
            print(f"    {v['name']}: no scene tells it from the model (accepted, at no cost, until a scene does)",
                  file=out)
        needed = {c: s for c, s in v["matched_by"].items() if c in correct}
        if needed:
            cases = "; ".join(f"{c} ({', '.join(s)})" for c, s in needed.items())
            print(f"      matched by the correct case(s) {cases}", file=out)
        elif v["differs"]:
            print("      UNTESTED: no correct case of the corpus is written like it (add one)", file=out)
        if v["missing"]:
            print(f"      no reference for {', '.join(v['missing'])}: run 'grader reference build'", file=out)
