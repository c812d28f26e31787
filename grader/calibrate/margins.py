"""The margins, from the per-scene numbers of every corpus case (pure: no GL, no files).

A scene *catches* a mistake when the mistake fails that scene's rule (gate or SSIM floor).
Per scene and metric the margin is the worst correct variant against the best-scoring
mistake; per assignment, a threshold sits inside the margin when every correct variant
passes every scene and every mistake fails at least one.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..result import Status

if TYPE_CHECKING:
    from .scores import CaseScores


def _pick(items, key, best):
    """(value, case) of the min/max of field ``key`` over items [(case, SceneScores)], or (None, None)."""
    items = [(getattr(m, key), c) for c, m in items if getattr(m, key) is not None]
    if not items:
        return None, None
    return (min if best == "min" else max)(items)


def analyse(assignment, cases, results: dict[str, CaseScores]) -> dict:
    """``cases``: corpus Cases; ``results``: score_cases()'s ``cases``. Returns a JSON-able report."""
    correct = [c for c in cases if c.correct]
    mistakes = [c for c in cases if not c.correct]
    scenes_out = []
    caught_by: dict[str, list[str]] = {c.name: [] for c in mistakes}
    broken = [c.name for c in cases if not Status(results[c.name].status).rendered]
    for scene in assignment.scenes:
        def metrics(group):
            return [(c.name, results[c.name].scenes[scene.name]) for c in group
                    if Status(results[c.name].status).rendered]

        cm, mm = metrics(correct), metrics(mistakes)
        caught = [name for name, m in mm if not m.passed]
        for name in caught:
            caught_by[name].append(scene.name)
        closest = [(n, m) for n, m in mm if not m.passed]
        t = scene.thresholds
        scenes_out.append({
            "name": scene.name, "hidden": scene.hidden,
            "thresholds": {"max_failing_fraction": t.max_failing_fraction, "min_ssim": t.min_ssim,
                           "tolerance": t.tolerance, "shift_radius": t.shift_radius},
            "correct_worst": {"failing_fraction": _pick(cm, "failing_fraction", "max"),
                              "ssim": _pick(cm, "ssim", "min")},
            "mistake_best": {"failing_fraction": _pick(mm, "failing_fraction", "min"),
                             "ssim": _pick(mm, "ssim", "max")},
            "closest_caught": {"failing_fraction": _pick(closest, "failing_fraction", "min"),
                               "ssim": _pick(closest, "ssim", "max")},
            "correct_failures": [n for n, m in cm if not m.passed],
            "caught": caught,
        })
    for s in scenes_out:
        others = set().union(*[set(o["caught"]) for o in scenes_out if o is not s])
        s["unique"] = sorted(set(s["caught"]) - others)
        # redundant: no mistake is caught by this scene alone, so this one scene can go without losing a
        # mistake; several such scenes together may not (each mistake caught twice makes every scene redundant)
        s["redundant"] = not s["unique"]
        s["catches_nothing"] = not s["caught"]  # truly redundant: it could go whatever else goes
    mistakes_out = []
    for c in mistakes:
        per = results[c.name].scenes
        strongest = max(per, key=lambda n: per[n].failing_fraction or 0.0) if per else None
        mistakes_out.append({"name": c.name, "family": c.family, "description": c.description,
                             "caught_by": caught_by[c.name], "status": results[c.name].status,
                             "strongest_scene": strongest,
                             "failing_fraction": per[strongest].failing_fraction if strongest else None,
                             "min_ssim": min((m.ssim for m in per.values() if m.ssim is not None),
                                             default=None)})
    graded = [m for m in mistakes_out if Status(m["status"]).rendered]
    limits = {s["name"]: s["thresholds"] for s in scenes_out}
    # the worst correct case is the one closest to (or furthest past) its own scene's limit: scenes may set
    # their own, so the comparison printed is with that scene's, never with another's
    ff_rows = [(s["correct_worst"]["failing_fraction"][0] or 0.0, s["correct_worst"]["failing_fraction"][1],
                s["name"]) for s in scenes_out]
    worst_ff_row = max(ff_rows, key=lambda r: r[0] - limits[r[2]]["max_failing_fraction"], default=(0.0, None, None))
    ssim_rows = [(s["correct_worst"]["ssim"][0] if s["correct_worst"]["ssim"][0] is not None else 1.0,
                  s["correct_worst"]["ssim"][1], s["name"]) for s in scenes_out]
    worst_ssim_row = min(ssim_rows, key=lambda r: r[0] - limits[r[2]]["min_ssim"], default=(1.0, None, None))
    worst_ff, worst_ssim = worst_ff_row[0], worst_ssim_row[0]
    weakest = min(graded, key=lambda m: m["failing_fraction"] if m["failing_fraction"] is not None else 0.0,
                  default=None)
    best_ssim = max(graded, key=lambda m: m["min_ssim"] if m["min_ssim"] is not None else -1.0, default=None)
    thr_ff = min(s["thresholds"]["max_failing_fraction"] for s in scenes_out)
    thr_ssim = max(s["thresholds"]["min_ssim"] for s in scenes_out)
    ff_limit = limits[worst_ff_row[2]]["max_failing_fraction"] if worst_ff_row[2] else thr_ff
    ssim_floor = limits[worst_ssim_row[2]]["min_ssim"] if worst_ssim_row[2] else thr_ssim
    weakest_limit = (limits[weakest["strongest_scene"]]["max_failing_fraction"]
                     if weakest and weakest["strongest_scene"] in limits else thr_ff)
    correct_failures = [(n, s["name"]) for s in scenes_out for n in s["correct_failures"]]
    uncaught = [m["name"] for m in mistakes_out if not m["caught_by"] and Status(m["status"]).rendered]
    return {
        "assignment": assignment.name,
        "correct_variants": [c.name for c in correct],
        "scenes": scenes_out,
        "mistakes": mistakes_out,
        "uncaught": uncaught,
        "correct_failures": correct_failures,
        "not_graded": broken,  # compile errors, crashes: a correct variant here is a corpus bug
        "cover": smallest_cover(scenes_out),
        "margin": {
            # threshold: the strictest scene's limit (as before); *_limit: the limit of the scene named beside
            "failing_fraction": {"worst_correct": worst_ff, "threshold": thr_ff,
                                 "worst_correct_case": worst_ff_row[1], "worst_correct_scene": worst_ff_row[2],
                                 "worst_correct_limit": ff_limit,
                                 "weakest_mistake": weakest["failing_fraction"] if weakest else None,
                                 "weakest_mistake_case": weakest["name"] if weakest else None,
                                 "weakest_mistake_scene": weakest["strongest_scene"] if weakest else None,
                                 "weakest_mistake_limit": weakest_limit},
            "ssim": {"worst_correct": worst_ssim, "threshold": thr_ssim,
                     "worst_correct_case": worst_ssim_row[1], "worst_correct_scene": worst_ssim_row[2],
                     "worst_correct_floor": ssim_floor,
                     "best_mistake": best_ssim["min_ssim"] if best_ssim else None,
                     "best_mistake_case": best_ssim["name"] if best_ssim else None},
        },
        "ok": not uncaught and not correct_failures and not broken,
    }


def smallest_cover(scenes_out: list) -> list:
    """A small set of scenes that together catch every mistake any scene catches (greedy: the scene catching
    most of those still uncaught first, ties in the YAML's order): how many scenes the corpus really needs."""
    left = set().union(*[set(s["caught"]) for s in scenes_out]) if scenes_out else set()
    chosen: list[str] = []
    while left:
        best = max(scenes_out, key=lambda s: len(left & set(s["caught"])))
        chosen.append(best["name"])
        left -= set(best["caught"])
    return chosen
