"""Build and verify reference images through an isolated worker."""

from __future__ import annotations

import json
import sys
from importlib import metadata

import numpy as np

from ..atomic import write_text
from ..errors import job_failure_line
from ..handout import write_handout
from ..images import to_rgba8, write_png, read_reference_png
from ..course import MANIFEST
from ..refstore import load_manifest, reference_key, reference_label, solution_files, solution_hash
from ..sandbox import Worker
from ..course.model import variant_names
from ..course.yamlcheck import SceneError
from .jobs import RenderedReferences, render_assignment

def package_versions() -> dict:
    """The installed versions of the grader's own dependencies (from its metadata: pyproject.toml's list)."""
    import re

    out: dict[str, str | None] = {}
    for requirement in metadata.requires("shader-grader") or []:
        if "extra ==" in requirement:
            continue
        name = re.split(r"[<>=!~; \[]", requirement, maxsplit=1)[0]
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def run(args) -> int:
    try:
        names = [args.assignment] if args.assignment else args.course.names()
        assignments = [args.course.load(n) for n in names]
    except SceneError as exc:
        print(f"grader: {exc}", file=sys.stderr)
        return 2
    with Worker() as worker:
        return build(worker, args.course, assignments, not args.no_handouts) if args.action == "build" \
            else verify(worker, args.course, assignments)


def _render_all(worker, course, assignment, variant=None) -> RenderedReferences:
    result = worker.call(render_assignment, timeout=300, course=course,
                         assignment=assignment.name, variant=variant)
    if result.status != "ok" or result.value is None:
        which = assignment.name + (f" (accepted variant {variant})" if variant else "")
        raise SystemExit(job_failure_line(result, f"rendering the {which} references"))
    return result.value


def _solutions(assignment) -> list:
    """The model solution (None) and the accepted variants, in the YAML's order."""
    return [None, *variant_names(assignment)]


def build(worker, course, assignments, handouts: bool) -> int:
    """Render and store every scene's reference, the model solution's and each accepted variant's;
    an assignment with a reference that must not be graded against (refstore.reference_problems) is
    refused as a whole: nothing of it is written."""
    manifest = load_manifest(course.images_dir)
    manifest.pop("problem", None)  # an unreadable manifest is written afresh
    refused, built = 0, []
    for a in assignments:
        renders = [r for s in a.scenes for r in s.renders]
        values: dict[str | None, RenderedReferences] = {}  # variant (None: the model) -> its renders
        problems: dict[str, list[str]] = {}  # problem -> the scenes that have it (an unused uniform concerns them all)
        for variant in _solutions(a):
            if variant is not None and not solution_files(course.solutions_dir, a.name, variant, a.files)[1].is_file():
                problems.setdefault(f"the accepted variant {variant} has no solution: write "
                                    f"reference/solutions/{a.name}/variants/{variant}/{a.fragment_file} (and its "
                                    f"{a.vertex_file} where it differs from the model's)", []).extend(
                    r.label for r in renders)
                continue
            values[variant] = _render_all(worker, course, a, variant)
            for scene in renders:
                for p in values[variant].scenes[scene.label].problems:
                    p = p if variant is None else f"(accepted variant {variant}) {p}"
                    problems.setdefault(p, []).append(scene.label)
        if problems:
            for problem, names in problems.items():
                which = names[0] if len(names) == 1 else ("every scene" if len(names) == len(renders)
                                                          else "{" + ", ".join(names) + "}")
                print(f"grader: refusing {a.name}/{which}: {problem}", file=sys.stderr)
            print(f"grader: nothing of {a.name} was written; fix its solution or its scenes "
                  f"(assignments/{a.path.name})", file=sys.stderr)
            refused += 1
            continue
        built.append(a)
        live = set()
        for variant, value in values.items():
            manifest["renderer"] = value.renderer
            sol = solution_hash(course.solutions_dir, a.name, variant, a.files)
            for scene in renders:
                frame = value.scenes[scene.label]
                label = reference_label(scene, variant)
                rel = f"{label}.png"
                write_png(course.images_dir / rel, to_rgba8(frame.image, frame.coverage))
                manifest.setdefault("images", {})[label] = {
                    "file": rel, "key": reference_key(scene, sol), "scene_hash": scene.render_hash,
                    "solution_hash": sol, "covered_pixels": int(frame.coverage.sum()),
                }
                live.add(label)
                print(f"wrote reference/images/{rel} ({int(frame.coverage.sum())} covered pixels)")
        # drop entries of scenes (and variants) that no longer exist
        for key in [k for k in manifest["images"] if k.startswith(a.name + "/") and k not in live]:
            (course.images_dir / manifest["images"].pop(key)["file"]).unlink(missing_ok=True)
    if built:
        manifest["packages"] = package_versions()
        manifest["images"] = dict(sorted(manifest.get("images", {}).items()))
        write_text(course.images_dir / MANIFEST, json.dumps(manifest, indent=2) + "\n")
    if handouts:
        for a in built:
            path = write_handout(a)
            print(f"wrote {path.relative_to(path.parent.parent)}")
    _note_stale_mistakes(built, course.mistakes_dir)
    return 1 if refused else 0


def _note_stale_mistakes(assignments, root) -> None:
    """The diagnosis ignores mistake renders of scenes that changed (``root``: the course's mistakes
    folder); say how to rebuild them."""
    from ..diagnosis import MistakeStore

    store = MistakeStore(root)
    cases = store.manifest.get("assignments", {})
    for a in assignments:
        hashes = {r.label: r.render_hash for s in a.scenes for r in s.renders}
        stale = sorted({scene for entry in cases.get(a.name, {}).values()
                        for scene, where in entry.get("scenes", {}).items()
                        if hashes.get(scene) != where.get("scene_hash")})
        stale += [n for n in hashes if not any(n in e.get("scenes", {}) for e in cases.get(a.name, {}).values())]
        if stale or a.name not in cases:
            print(f"note: the known-mistake renders of {a.name} are missing or stale"
                  f"{' (' + ', '.join(stale) + ')' if stale else ''}: run 'grader calibrate --assignment "
                  f"{a.name} --write-mistakes' so failing scenes keep their hints")


def verify(worker, course, assignments) -> int:
    from ..compare import compare
    from ..rule import Rule

    manifest = load_manifest(course.images_dir)
    bad = 0
    renderer = "?"
    if manifest.get("problem"):
        print(f"grader: {manifest['problem']}", file=sys.stderr)
    print(f"stored by: {manifest.get('renderer', '?')}")
    for a in assignments:
        for variant in _solutions(a):
            try:
                sol = solution_hash(course.solutions_dir, a.name, variant, a.files)
            except OSError:
                print(f"MISSING {a.name} (accepted variant {variant}): no solution under "
                      f"reference/solutions/{a.name}/variants/{variant}/")
                bad += 1
                continue
            value = _render_all(worker, course, a, variant)
            renderer = value.renderer
            for scene in (r for s in a.scenes for r in s.renders):
                label = reference_label(scene, variant)
                entry = manifest.get("images", {}).get(label)
                if not entry or entry["key"] != reference_key(scene, sol):
                    print(f"STALE  {label}: the scene or the solution changed since the image was built")
                    bad += 1
                    continue
                stored, stored_cov = read_reference_png(course.images_dir / entry["file"])
                fresh = value.scenes[scene.label]
                if fresh.problems:
                    print(f"REFUSED {label}: {'; '.join(fresh.problems)}")
                    bad += 1
                    continue
                result = compare(fresh.image, fresh.coverage, stored, stored_cov, scene.thresholds)
                diff = np.abs(fresh.image - stored).max() * 255
                exact = diff == 0 and np.array_equal(fresh.coverage, stored_cov)
                same = Rule.of(scene).passes(result)
                verdict = "OK" if same else "DIFFERS"
                bad += not same
                print(f"{verdict:6} {label}: {'bit-exact' if exact else f'max diff {diff:.0f}/255'}, "
                      f"SSIM {result.ssim:.5f}, {100 * result.failing_fraction:.3f} % outside tolerance")
    print(f"fresh render by: {renderer}")
    return 1 if bad else 0
