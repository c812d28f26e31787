"""The calibrate verb's work: grade the corpus through a worker, print the margins, store mistake renders."""

from __future__ import annotations

import hashlib
import json
import shutil
import sys
from pathlib import Path

from ..errors import job_failure_line
from ..atomic import write_json, write_text
from ..grading import Sources
from ..images import write_png
from ..course import MANIFEST
from ..refstore import ReferenceStore
from ..sandbox import Worker
from ..course.yamlcheck import SceneError
from ..corpus import CorpusError, load_corpus, load_template
from ..diagnosis import TEMPLATE, source_hash
from .claims import CLAIMS_FILE, check_texts, load_claims, unchecked_texts
from .coverage import measure as measure_coverage, print_coverage
from .variants import measure as measure_variants, print_variants
from .margins import analyse
from .jobs import score_cases
from .scores import CaseScores



def _pct(x):
    return "   -  " if x is None else f"{100 * x:5.2f}%"


def _ssim(x):
    return "  -   " if x is None else f"{x:.4f}"


def print_report(r: dict, out=sys.stdout) -> None:
    m = r["margin"]
    print(f"\n{r['assignment']}: {len(r['mistakes'])} mistakes, {len(r['correct_variants'])} correct variants",
          file=out)
    print(f"  {'scene':40} {'limits':>13} | {'worst correct':>13} | {'best-scoring mistake, per metric':^58} | "
          f"{'closest caught mistake':^30} | caught unique", file=out)
    print(f"  {'':40} {'fail%  SSIM':>13} | {'fail%  SSIM':>13} | {'fail% (case)':^28} {'SSIM (case)':^29} | "
          f"{'fail% (case)':^30} |", file=out)
    for s in r["scenes"]:
        cw, cc, mb = s["correct_worst"], s["closest_caught"], s["mistake_best"]
        t = s["thresholds"]
        name = s["name"] + (" (hidden)" if s["hidden"] else "")
        print(f"  {name:40} {_pct(t['max_failing_fraction'])} {_ssim(t['min_ssim'])} | "
              f"{_pct(cw['failing_fraction'][0])} {_ssim(cw['ssim'][0])} | "
              f"{_pct(mb['failing_fraction'][0])} {str(mb['failing_fraction'][1] or '-'):21.21} "
              f"{_ssim(mb['ssim'][0])} {str(mb['ssim'][1] or '-'):22.22} | "
              f"{_pct(cc['failing_fraction'][0])} {str(cc['failing_fraction'][1] or '-'):23.23} | "
              f"{len(s['caught']):6} {len(s['unique']):6}", file=out)
    ff, ss = m["failing_fraction"], m["ssim"]
    print(f"  margin, failing fraction: {_failing_margin(ff, r)}", file=out)
    print(f"  margin, SSIM: {_ssim_margin(ss)}", file=out)
    fewest = min(r["mistakes"], key=lambda x: len(x["caught_by"]), default=None)
    if fewest is not None and fewest["caught_by"]:
        print(f"  fewest scenes catching one mistake: {len(fewest['caught_by'])} ({fewest['name']}: "
              f"{', '.join(fewest['caught_by'])})", file=out)
    for line in _redundancy_lines(r):
        print(f"  {line}", file=out)
    for name in r["uncaught"]:
        print(f"  UNCAUGHT mistake {name}: passes every scene; add or change a scene that shows it", file=out)
    for name, scene in r["correct_failures"]:
        print(f"  CORRECT VARIANT FAILS {name} in {scene}", file=out)
    for name in r["not_graded"]:
        print(f"  NOT GRADED {name}: did not build or crashed", file=out)
    true = r.get("text_claims") or []
    if true:
        print(f"  scene texts: {len(true)} claims checked, each backed by a mistake the scene catches", file=out)
    for m in r.get("text_mismatches") or []:
        print(f"  TEXT of {m['scene']} is not true: {m['problem']}", file=out)
    if "claims_file" in r and r["claims_file"] is None:
        print(f"  scene texts NOT CHECKED: the corpus has no {CLAIMS_FILE} (docs/assignments.md, "
              f"\"Scene texts: claims.yaml\")", file=out)
    elif r.get("text_unchecked"):
        print(f"  scene texts NOT CHECKED (they make no claim {CLAIMS_FILE} lists): {', '.join(r['text_unchecked'])}",
              file=out)


def _relation(a: float, b: float) -> str:
    return "<" if a < b else "=" if a == b else ">"


def _failing_margin(ff: dict, r: dict) -> str:
    """The failing-fraction margin in words that are true: each comparison printed is the one measured, with
    the limit of the scene it was measured in."""
    worst, limit = ff["worst_correct"], ff.get("worst_correct_limit", ff["threshold"])
    where = (f" ({ff['worst_correct_case']} in {ff['worst_correct_scene']})"
             if ff.get("worst_correct_case") and worst > 0 else "")
    text = (f"worst correct {_pct(worst)}{where} {'<=' if worst <= limit else '>'} limit {_pct(limit)}"
            + ("" if worst <= limit else ": a correct variant fails the gate"))
    weakest = ff["weakest_mistake"]
    if weakest is None:
        return text + "; no mistake graded"
    w_limit = ff.get("weakest_mistake_limit", ff["threshold"])
    mistake = f"{ff['weakest_mistake_case']} in {ff['weakest_mistake_scene']}"
    if weakest > w_limit:
        return text + f"; limit {_pct(w_limit)} < weakest mistake at its strongest scene {_pct(weakest)} ({mistake})"
    uncaught = ff["weakest_mistake_case"] in r["uncaught"]
    return text + (f"; weakest mistake at its strongest scene {_pct(weakest)} ({mistake}) "
                   f"{_relation(weakest, w_limit)} its limit {_pct(w_limit)}: "
                   + ("UNCAUGHT" if uncaught else "caught there by the SSIM floor or NaN pixels, not by the gate"))


def _ssim_margin(ss: dict) -> str:
    worst, floor = ss["worst_correct"], ss.get("worst_correct_floor", ss["threshold"])
    where = f" ({ss['worst_correct_case']} in {ss['worst_correct_scene']})" if ss.get("worst_correct_case") else ""
    text = (f"worst correct {_ssim(worst)}{where} {'>=' if worst >= floor else '<'} floor {_ssim(floor)}"
            + ("" if worst >= floor else ": a correct variant fails the SSIM floor"))
    return text + f"; best mistake's lowest SSIM {_ssim(ss['best_mistake'])} ({ss['best_mistake_case']})"


def _redundancy_lines(r: dict) -> list:
    """What the scenes' catches say about redundancy, in words that are true: a scene no mistake needs alone
    can go by itself, but when every mistake is caught twice every scene is such a scene, and they cannot
    all go; so say which scenes alone catch something, how few scenes catch everything, and flag only the
    scenes that catch nothing at all."""
    scenes = r["scenes"]
    out = []
    unique = [s for s in scenes if s["unique"]]
    shared = [s["name"] for s in scenes if s["redundant"] and s["caught"]]
    if unique:
        out.append("scenes that alone catch a mistake: " + "; ".join(
            f"{s['name']} ({', '.join(s['unique'])})" for s in unique))
    if shared and not unique:
        out.append("no scene alone catches a mistake: each caught mistake fails two scenes or more (any one scene "
                   "can go without losing a mistake, not all of them)")
    elif shared:
        out.append(f"scenes whose every caught mistake another scene catches too (any one of them can go without "
                   f"losing a mistake, not all of them): {', '.join(shared)}")
    cover = r.get("cover") or []
    if cover and len(cover) < len(scenes):
        out.append(f"a smallest set of scenes found that catches every caught mistake: {len(cover)} of "
                   f"{len(scenes)} ({', '.join(cover)})")
    nothing = [s["name"] for s in scenes if s.get("catches_nothing", not s["caught"])]
    if nothing:
        out.append(f"REDUNDANT scenes (catch no mistake at all): {', '.join(nothing)}")
    return out


def write_mistakes(assignment, cases, results: dict[str, CaseScores], renderer: str, root: Path,
                   template=None) -> int:
    """Store the renders of the hinted mistakes in the scenes they fail (under ``root``: the course's
    reference/mistakes/), with a manifest entry each;
    and the starter template's (``template``: corpus.Template), kind "template", with its source hash."""
    manifest_path = root / MANIFEST
    manifest = json.loads(manifest_path.read_text()) if manifest_path.is_file() else {"assignments": {}}
    shutil.rmtree(root / assignment.name, ignore_errors=True)
    entries, count = {}, 0
    for case in cases:
        if case.correct or not case.hint:
            continue
        res = results[case.name]
        images = res.images or {}  # score_cases kept the renders of every hinted mistake
        scenes = {}
        for scene in assignment.scenes:
            if res.scenes[scene.name].passed:
                continue  # looks like the reference there: it could never be the clearly best match
            for render in scene.renders:  # each frame of an animated scene
                rel = f"{assignment.name}/{case.name}/{render.label}.png"
                write_png(root / rel, images[render.label])
                scenes[render.label] = {"file": rel, "scene_hash": render.render_hash}
                count += 1
        entries[case.name] = {"hint": case.hint, "family": case.family, "description": case.description,
                              "shader_hash": hashlib.sha256(case.vertex + case.fragment).hexdigest(),
                              "scenes": scenes}
    if template is not None and TEMPLATE in results:
        kept = results[TEMPLATE]
        images = kept.images or {}  # kept by score_cases too
        scenes = {}
        for scene in assignment.scenes:
            if kept.scenes[scene.name].passed:
                continue
            for render in scene.renders:
                rel = f"{assignment.name}/{TEMPLATE}/{render.label}.png"
                write_png(root / rel, images[render.label])
                scenes[render.label] = {"file": rel, "scene_hash": render.render_hash}
                count += 1
        entries[TEMPLATE] = {"kind": "template", "hint": template.hint,
                             "description": f"the starter template, student_template/{assignment.name}/",
                             "source_hash": source_hash(template.vertex, template.fragment), "scenes": scenes}
    regions = write_regions(assignment, root)
    if not isinstance(manifest.get("regions"), dict):  # absent, or hand-edited into something else
        manifest["regions"] = {}
    manifest["regions"].pop(assignment.name, None)
    if regions:
        manifest["regions"][assignment.name] = regions
    manifest["regions"] = dict(sorted(manifest["regions"].items()))
    manifest["renderer"] = renderer
    manifest.setdefault("assignments", {})[assignment.name] = entries
    manifest["assignments"] = dict(sorted(manifest["assignments"].items()))
    write_text(manifest_path, json.dumps(manifest, indent=2) + "\n")
    return count


def write_regions(assignment, root: Path) -> dict:
    """Each render's region map (grader/oracle/regions.py: ambient, diffuse or highlight per pixel, and the
    base colour), under ``root/<assignment>/_regions/``, for "what the render shows" (grader/appearance.py):
    {render label: {file, scene_hash}}; empty where the lighting model is not one the map knows. The
    scene_hash is the render's declared identity, never a computed float: a map's bytes decide nothing."""
    from ..oracle.regions import region_map

    out = {}
    for scene in assignment.scenes:
        for render in scene.renders:
            rgba = region_map(render)
            if rgba is None:
                return {}
            rel = f"{assignment.name}/_regions/{render.label}.png"
            write_png(root / rel, rgba)
            out[render.label] = {"file": rel, "scene_hash": render.render_hash}
    return out


def run(args) -> int:
    course = args.course
    corpus_dir = Path(args.corpus) if args.corpus else course.corpus_dir
    try:
        names = [args.assignment] if args.assignment else course.names()
        assignments = [course.load(n) for n in names]
        corpora = {a.name: load_corpus(a.name, corpus_dir, a.files) for a in assignments}
        claims_path = corpus_dir / CLAIMS_FILE
        claims = load_claims(claims_path)
        templates = {a.name: load_template(a.name, corpus_dir, course.template_dir, a.files) if args.write_mistakes
                     else None for a in assignments}
    except (SceneError, CorpusError) as exc:
        print(f"grader: {exc}", file=sys.stderr)
        return 2
    out = sys.stderr if args.json == "-" else sys.stdout
    if not claims_path.is_file():
        print(f"grader: note: no {claims_path}: no scene's \"tests\" text is checked against what the scene "
              f"catches (docs/assignments.md, \"Scene texts: claims.yaml\")", file=out)
    reports, renderer = [], ""
    with Worker() as worker:
        for a in assignments:
            cases = corpora[a.name]
            keep = [c.name for c in cases if args.write_mistakes and not c.correct and c.hint]
            jobs = [(c.name, Sources(c.vertex, c.fragment, *a.files)) for c in cases]
            template = templates[a.name]
            if template is not None:  # graded beside the corpus, kept out of the margins
                keep.append(TEMPLATE)
                jobs.append((TEMPLATE, Sources(template.vertex, template.fragment, *a.files)))
            result = worker.call(score_cases, timeout=600, course=course,
                                 assignment=a.name, cases=jobs, keep_images=keep)
            if result.status != "ok" or result.value is None:
                print(job_failure_line(result, f"calibrating {a.name}"), file=sys.stderr)
                return 2
            value = result.value
            renderer = value.renderer
            if value.stale:
                print(f"grader: note: stale reference images rendered afresh: {', '.join(value.stale)}",
                      file=out)
            template_result = value.cases.pop(TEMPLATE, None)
            correct = {c.name for c in cases if c.correct}
            report = analyse(a, cases, value.cases)
            caught = {sc["name"]: sc["caught"] for sc in report["scenes"]}
            report["text_claims"], report["text_mismatches"] = check_texts(
                a, caught, {c.name for c in cases if not c.correct}, claims)
            report["text_unchecked"] = unchecked_texts(a, claims)
            report["claims_file"] = str(claims_path) if claims_path.is_file() else None
            report["ok"] = report["ok"] and not report["text_mismatches"]
            report["renderer"] = renderer
            report["cases"] = {n: c.to_json() for n, c in value.cases.items()}
            report["coverage"] = measure_coverage(worker, course, a)
            report["variants"] = measure_variants(a, value.cases, correct,
                                                  ReferenceStore(course.images_dir, course.solutions_dir,
                                                                 files=course.shader_files))
            print_report(report, out)
            print_variants(report["variants"], correct, out)
            print_coverage(report["coverage"], out)
            if args.write_mistakes:
                if template_result is not None:
                    value.cases[TEMPLATE] = template_result
                n = write_mistakes(a, cases, value.cases, renderer, course.mistakes_dir, template=templates[a.name])
                print(f"  wrote {n} mistake renders under reference/mistakes/{a.name}/", file=out)
            reports.append(report)
    print(f"\nrenderer: {renderer}", file=out)
    if args.json:
        write_json({"renderer": renderer, "assignments": reports}, args.json)
    return 0 if all(r["ok"] for r in reports) else 1
