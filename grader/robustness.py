"""Correct shaders must pass everywhere: the grader's verdict under simulated driver differences.

Renders differ between drivers in ways no student controls: where an edge's pixels fall
(sub-pixel snapping, fill rules), multisampling, the precision of the render target, and
the maths library of the shader compiler. This module renders shaders (the reference
solutions, the corpus's correct variants and, for contrast, its mistakes) under
perturbations that stand for those differences and grades each render against the
stored references with the scenes' own thresholds:

``jitter``     the projection moved by a sub-pixel translation (up to ±0.5 px each way);
``msaa``       multisampling toggled (4 samples when the scene has none, off otherwise);
``fp16``       a half-float colour target instead of float32;
``oracle``     references from another implementation altogether: grader/oracle/'s
               float64 NumPy render (quantised to 8 bits) instead of the GL image, also
               with pow() at the worst precision GLSL 4.60 §4.7.1 allows a driver;
``mesa``       (:func:`cross_mesa`) the same grading in a worker that loads a second Mesa
               (e.g. 25.0.7 from bookworm-backports next to Debian 12's 22.3.6).

The worker side is :func:`simulate` (a job for :class:`grader.sandbox.Worker`); the
parent side is :func:`run` and ``python -m grader.robustness`` (a table and JSON).
Measured figures: docs/accuracy.md, "Cross-driver robustness".
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from .course.model import DEFAULT_FILES

@dataclass(frozen=True)
class Perturbation:
    """One simulated driver difference; ``jitter`` in pixels (x right, y up); ``msaa_toggle`` flips the scene's MSAA."""

    name: str
    jitter: tuple = (0.0, 0.0)
    msaa_toggle: bool = False
    color_dtype: str = "f4"
    oracle_reference: bool = False
    pow_error: int = 0  # with oracle_reference: pow() at the edge of GLSL's precision (grader.oracle.spec_pow)


PERTURBATIONS = (
    Perturbation("none"),
    Perturbation("jitter +0.5x", jitter=(0.5, 0.0)),
    Perturbation("jitter -0.5x", jitter=(-0.5, 0.0)),
    Perturbation("jitter +0.5y", jitter=(0.0, 0.5)),
    Perturbation("jitter -0.5y", jitter=(0.0, -0.5)),
    Perturbation("jitter +0.5x+0.5y", jitter=(0.5, 0.5)),
    Perturbation("jitter -0.3x+0.4y", jitter=(-0.3, 0.4)),
    Perturbation("msaa toggled", msaa_toggle=True),
    Perturbation("fp16 target", color_dtype="f2"),
    Perturbation("jitter+msaa+fp16", jitter=(0.5, -0.5), msaa_toggle=True, color_dtype="f2"),
    Perturbation("oracle references", oracle_reference=True),
    Perturbation("oracle refs, pow at GLSL limit", oracle_reference=True, pow_error=1),
)
BY_NAME = {p.name: p for p in PERTURBATIONS}



class SimulatedRender(NamedTuple):
    """One shader's render of one scene under one perturbation, graded as grading does."""

    variant: str  # the shader's name (a corpus case, "reference solution")
    expect: str  # pass | fail
    perturbation: str
    scene: str  # the render's label
    ssim: float
    failing_fraction: float
    passed: bool
    margin_ok: bool  # passed with the margin below (and no NaN/Inf)


class Simulation(NamedTuple):
    renderer: str
    results: list[SimulatedRender]
    build_errors: dict[str, str]  # shader -> why it did not build


class References(NamedTuple):
    renderer: str
    references: dict[str, tuple[np.ndarray, np.ndarray]]  # render label -> (image, coverage)


# "with margin": a correct shader may use at most this share of a scene's allowance
MARGIN_SHARE = 0.5  # of max_failing_fraction
SSIM_MARGIN = 0.02  # above min_ssim


def jittered_projection(projection: np.ndarray, resolution, jitter) -> np.ndarray:
    """The projection followed by a translation of ``jitter`` pixels in window space.

    x_ndc moves by 2·dx/width: x_clip' = x_clip + (2·dx/width)·w_clip, i.e. row 0 of the
    matrix gains (2·dx/width) × row 3 (likewise y with the height).
    """
    p = np.array(projection, dtype=np.float64)
    dx, dy = jitter
    w, h = resolution
    p[0] += (2.0 * dx / w) * p[3]
    p[1] += (2.0 * dy / h) * p[3]
    return p


def margin_ok(scene, ssim: float, failing_fraction: float) -> bool:
    t = scene.thresholds
    return failing_fraction <= MARGIN_SHARE * t.max_failing_fraction and ssim >= t.min_ssim + SSIM_MARGIN


# --------------------------------------------------------------------------- shaders to try

def solution_sources(course, assignment: str) -> dict:
    from .refstore import solution_files

    vert, frag = solution_files(course.solutions_dir, assignment, files=course.shader_files(assignment))
    return {"reference solution": (vert.read_bytes(), frag.read_bytes(), "pass")}


def corpus_sources(assignment: str, corpus_dir: Path, files: tuple = DEFAULT_FILES) -> dict:
    """Case name -> (vertex bytes, fragment bytes, expect) from <corpus_dir>/<assignment>/<case>/."""
    from .corpus import usable_cases

    def skipped(message: str) -> None:
        print(f"robustness: skipping {message}", file=sys.stderr)

    return {c.name: (c.vertex, c.fragment, c.expect)
            for c in usable_cases(assignment, Path(corpus_dir), warn=skipped, files=files)}


# --------------------------------------------------------------------------- worker side

def _oracle_reference(state, scene, pow_error: int = 0):
    from .workerstate import OracleKey

    key = OracleKey(scene.assignment, scene.label, scene.render_hash, pow_error)
    if key not in state.oracle_references:
        from . import oracle
        from .compare import quantize

        frame = oracle.render(scene, pow_error=pow_error)
        state.oracle_references[key] = (quantize(frame.color.astype(np.float32)), frame.coverage)
    return state.oracle_references[key]


def simulate(state, progress, course, assignment: str, sources: dict, perturbations=None,
             references: dict | None = None) -> Simulation:
    """Worker job: grade each shader of ``sources`` under each perturbation, every scene of ``course``'s
    ``assignment``.

    ``sources``: name -> (vertex bytes, fragment bytes, expect). ``references``: optional
    scene name -> (image, coverage) replacing the stored ones (cross-Mesa checks). A render the
    model's reference (stored, given or the oracle's) does not match exactly is compared with each
    accepted variant's stored reference too, and the closer kept, as grading does.
    Returns the renderer, a :class:`SimulatedRender` per shader, render and perturbation, and the shaders
    that did not build.
    """
    from . import compare as cmp
    from .draw import render_scene
    from .grading import Sources, build_program
    from .jobs import assignment_for, store_for
    from .rule import Rule
    from .course.model import variant_names

    a = assignment_for(state, course, assignment)
    store = store_for(state, course)
    renderer = state.renderer
    from .oracle import SHADED

    names = perturbations or [p.name for p in PERTURBATIONS]
    # the oracle renders only the lighting models it has a formula for (grader.lighting, docs/assignments.md)
    chosen = [BY_NAME[n] for n in names if not BY_NAME[n].oracle_reference or a.lighting_model in SHADED]
    results, build_errors = [], {}
    for variant, (vert, frag, expect) in sources.items():
        progress(f"building {variant}")
        program, doc = build_program(renderer, a, Sources(vert, frag, *a.files))
        if program is None:
            build_errors[variant] = "; ".join(e.text for e in doc.errors) or doc.status.value
            continue
        try:
            for scene in (r for s in a.scenes for r in s.renders):
                progress(f"{variant}: {scene.label}")
                for p in chosen:
                    projection = None
                    if p.jitter != (0.0, 0.0):
                        projection = jittered_projection(scene.projection_matrix, scene.resolution, p.jitter)
                    msaa = (0 if scene.msaa else 4) if p.msaa_toggle else scene.msaa
                    frame = render_scene(renderer, program, scene, projection_matrix=projection, msaa=msaa,
                                         color_dtype=p.color_dtype)
                    if p.oracle_reference:
                        ref, ref_cov = _oracle_reference(state, scene, p.pow_error)
                    elif references is not None:
                        ref, ref_cov = references[scene.label]
                    else:
                        ref, ref_cov = store.get(scene)
                    nonfinite = int((cmp.nonfinite_pixels(frame.color) & frame.coverage).sum())
                    image = cmp.quantize(frame.color)
                    rule = Rule.of(scene)
                    r = cmp.compare(image, frame.coverage, ref, ref_cov, scene.thresholds)
                    # an accepted variant's stored image, where the model's match is not exact (as grading does)
                    for name in variant_names(a) if not (rule.passes(r) and not r.failing_fraction) else ():
                        v_ref, v_cov = store.get(scene, name)
                        v = cmp.compare(image, frame.coverage, v_ref, v_cov, scene.thresholds)
                        if (rule.passes(v), -v.failing_fraction) > (rule.passes(r), -r.failing_fraction):
                            r = v
                    results.append(SimulatedRender(
                        variant, expect, p.name, scene.label, round(r.ssim, 6), round(r.failing_fraction, 6),
                        rule.passes(r, nonfinite),
                        bool(nonfinite == 0 and margin_ok(scene, r.ssim, r.failing_fraction))))
        finally:
            renderer.release(program)
    return Simulation(renderer.renderer, results, build_errors)


def render_references(state, progress, course, assignment: str, raw: bool = False) -> References:
    """Worker job: scene name -> (quantised image, coverage) of the reference solution on this driver;
    with ``raw`` the unquantised float32 colour instead of the 8-bit image."""
    from .jobs import assignment_for, render_with_solution, solution_program

    a = assignment_for(state, course, assignment)
    out = {}
    built = solution_program(state.renderer, course, a)
    try:
        for scene in (r for s in a.scenes for r in s.renders):
            image, coverage, frame, _ = render_with_solution(state.renderer, course, scene, a, built)
            out[scene.label] = (frame.color if raw else image, coverage)
    finally:
        state.renderer.release(built[0])
    return References(state.renderer.renderer, out)


# --------------------------------------------------------------------------- parent side

def mesa_environment(root: Path) -> dict:
    """Environment variables that make EGL load the Mesa extracted under ``root`` (a dpkg -x tree)."""
    root = Path(root).resolve()
    lib = root / "usr" / "lib" / "x86_64-linux-gnu"
    vendor = root / "usr" / "share" / "glvnd" / "egl_vendor.d" / "50_mesa.json"
    if not (lib / "libEGL_mesa.so.0").exists() or not vendor.is_file():
        raise FileNotFoundError(f"{root}: no extracted Mesa here (expected {lib}/libEGL_mesa.so.0); "
                                f"see 'python -m grader.robustness --fetch-mesa DIR'")
    # glvnd resolves a bare library name through the loader path; give it the full path instead
    icd = root / "egl_vendor_absolute.json"
    icd.write_text(json.dumps({"file_format_version": "1.0.0",
                               "ICD": {"library_path": str(lib / "libEGL_mesa.so.0")}}))
    return {"LD_LIBRARY_PATH": f"{lib}:{os.environ.get('LD_LIBRARY_PATH', '')}".rstrip(":"),
            "__EGL_VENDOR_LIBRARY_FILENAMES": str(icd), "LIBGL_DRIVERS_PATH": str(lib / "dri"),
            "GBM_BACKENDS_PATH": str(lib / "gbm")}


@contextmanager
def _environment(extra: dict):
    saved = {k: os.environ.get(k) for k in extra}
    os.environ.update(extra)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def start_worker(env: dict | None = None):
    """A sandbox worker, optionally spawned with extra environment (a second Mesa)."""
    from .sandbox import Worker

    w = Worker()
    with _environment(env or {}):
        w.start()
    return w


def _call(worker, job, timeout=600, **kwargs):
    result = worker.call(job, timeout=timeout, **kwargs)
    if result.status != "ok":
        raise RuntimeError(f"{job.__name__} {result.status}: {result.detail}")
    return result.value


def run(worker, course, assignment: str, sources: dict, perturbations=None, references=None) -> Simulation:
    return _call(worker, simulate, course=course, assignment=assignment, sources=sources,
                 perturbations=perturbations, references=references)


def cross_mesa(worker, other_worker, course, assignment: str, sources: dict) -> Simulation:
    """Both directions: references of this Mesa graded on the other, and the other's references graded here."""
    theirs = _call(other_worker, render_references, course=course, assignment=assignment)
    on_other = run(other_worker, course, assignment, sources, ["none"])  # stored (this Mesa's) references
    here = run(worker, course, assignment, sources, ["none"], references=theirs.references)
    results = [r._replace(perturbation="stored refs, other Mesa renders") for r in on_other.results] + \
        [r._replace(perturbation="other Mesa refs, this Mesa renders") for r in here.results]
    return Simulation(on_other.renderer, results, {**on_other.build_errors, **here.build_errors})


def summarise(results: list[SimulatedRender]) -> list[dict]:
    """Per (perturbation): worst expected-pass render and best-scoring mistake, over all scenes."""
    rows: dict[str, dict[str, Any]] = {}
    for r in results:
        row = rows.setdefault(r.perturbation, {"perturbation": r.perturbation, "correct_renders": 0,
                                                  "correct_failed": 0, "correct_without_margin": 0,
                                                  "worst_correct_failing": 0.0, "worst_correct_ssim": 1.0,
                                                  "worst_correct_where": "", "mistake_renders": 0,
                                                  "best_mistake_failing": None, "best_mistake_ssim": None,
                                                  "best_mistake_where": "", "mistakes": 0, "mistakes_caught": 0})
        where = f"{r.variant} @ {r.scene}"
        if r.expect == "pass":
            row["correct_renders"] += 1
            row["correct_failed"] += not r.passed
            row["correct_without_margin"] += not r.margin_ok
            if r.failing_fraction >= row["worst_correct_failing"]:
                row["worst_correct_failing"], row["worst_correct_where"] = r.failing_fraction, where
            row["worst_correct_ssim"] = min(row["worst_correct_ssim"], r.ssim)
        else:
            # a mistake is caught by its worst scene; its "best" scene is what a lenient grader would see
            row["mistake_renders"] += 1
    # best-scoring mistake: per mistake, the largest failing fraction over scenes (what catches it);
    # then the mistake whose largest is smallest (the hardest to catch)
    per_mistake: dict[tuple[str, str], SimulatedRender] = {}
    caught: dict[tuple[str, str], bool] = {}
    for r in results:
        if r.expect == "fail":
            k = (r.perturbation, r.variant)
            cur = per_mistake.get(k)
            if cur is None or r.failing_fraction > cur.failing_fraction:
                per_mistake[k] = r
            caught[k] = caught.get(k, False) or not r.passed
    for (pert, variant), r in per_mistake.items():
        row = rows[pert]
        row["mistakes"] += 1
        row["mistakes_caught"] += caught[(pert, variant)]
        if row["best_mistake_failing"] is None or r.failing_fraction < row["best_mistake_failing"]:
            row["best_mistake_failing"] = r.failing_fraction
            row["best_mistake_ssim"] = r.ssim
            row["best_mistake_where"] = f"{variant} (most caught @ {r.scene})"
    return list(rows.values())


def format_table(assignment: str, rows: list) -> str:
    lines = [f"{assignment}:",
             f"  {'perturbation':34} {'correct':>7} {'failed':>6} {'<margin':>7} {'worst fail%':>11} "
             f"{'worst SSIM':>10}  {'mistakes caught':>15} {'hardest mistake: max fail%':>26} {'SSIM':>6}"]
    for r in rows:
        mf = "-" if r["best_mistake_failing"] is None else f"{100 * r['best_mistake_failing']:.2f}"
        ms = "-" if r["best_mistake_ssim"] is None else f"{r['best_mistake_ssim']:.4f}"
        lines.append(f"  {r['perturbation']:34} {r['correct_renders']:7d} {r['correct_failed']:6d} "
                     f"{r['correct_without_margin']:7d} {100 * r['worst_correct_failing']:11.3f} "
                     f"{r['worst_correct_ssim']:10.4f}  {str(r['mistakes_caught']) + '/' + str(r['mistakes']):>15} {mf:>26} {ms:>6}")
    return "\n".join(lines)


def fetch_mesa(dest: Path, suite: str = "bookworm-backports", version: str = "25.0.7-2~bpo12+1",
               drm_version: str = "2.4.123-1~bpo12+1") -> Path:
    """Download a second Mesa's Debian packages with apt (a private state folder) and extract them.

    bookworm-backports carries Mesa 25.0.7 built for Debian 12's glibc 2.36 (the Debian 13
    build needs a newer glibc); it uses LLVM 15 like 22.3.6, so this varies Mesa, not LLVM.
    """
    import subprocess

    dest = Path(dest).resolve()
    apt = dest / "apt"
    for sub in ("lists/partial", "cache/archives/partial", "debs"):
        (apt / sub).mkdir(parents=True, exist_ok=True)
    sources = apt / "sources.list"
    sources.write_text(f"deb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] "
                       f"http://deb.debian.org/debian {suite} main\n")
    opts = [f"-oDir::Etc::SourceList={sources}", "-oDir::Etc::SourceParts=/dev/null",
            f"-oDir::State::Lists={apt / 'lists'}", f"-oDir::Cache={apt / 'cache'}",
            "-oDir::Etc::Preferences=/dev/null", "-oDebug::NoLocking=1"]
    subprocess.run(["apt-get", *opts, "update"], check=True, capture_output=True)
    packages = [f"mesa-libgallium={version}", f"libegl-mesa0={version}", f"libgbm1={version}",
                f"libgl1-mesa-dri={version}", f"libdrm2={drm_version}", f"libdrm-amdgpu1={drm_version}",
                f"libdrm-intel1={drm_version}"]
    subprocess.run(["apt-get", *opts, "download", *packages], check=True, capture_output=True, cwd=apt / "debs")
    root = dest / "root"
    for deb in sorted((apt / "debs").glob("*.deb")):
        subprocess.run(["dpkg-deb", "-x", str(deb), str(root)], check=True)
    return root


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m grader.robustness", description=__doc__.split("\n")[0])
    parser.add_argument("--assignment", action="append", help="only this assignment (repeatable)")
    parser.add_argument("--course", metavar="DIR", default=None,
                        help="the course folder (default: GRADER_HOME, else the grader's own folder)")
    parser.add_argument("--corpus", type=Path, default=None,
                        help="mistake corpus (default: the course's; tests/corpus in the grader's repository)")
    parser.add_argument("--no-corpus", action="store_true", help="reference solutions only")
    parser.add_argument("--perturbation", action="append", choices=list(BY_NAME), help="default: all")
    parser.add_argument("--mesa-root", type=Path, help="an extracted second Mesa: also grade across the two")
    parser.add_argument("--fetch-mesa", type=Path, metavar="DIR", help="download and extract Mesa 25 into DIR, exit")
    parser.add_argument("--json", type=Path, help="write every result here")
    args = parser.parse_args(argv)
    if args.fetch_mesa:
        try:
            root = fetch_mesa(args.fetch_mesa)
        except Exception as exc:  # apt's own message says what went wrong
            print(f"grader.robustness: fetching Mesa failed: {exc}", file=sys.stderr)
            return 1
        print(root)
        return 0
    from .cli import resolve_course
    from .course.yamlcheck import SceneError

    course, given_as = resolve_course(args.course)
    problem = course.problem(given_as)
    if problem:
        print(f"grader.robustness: {problem}", file=sys.stderr)
        return 2
    corpus = args.corpus or course.corpus_dir
    try:
        names = args.assignment or course.names()
        for n in names:
            course.load(n)
    except SceneError as exc:
        print(f"grader.robustness: {exc}", file=sys.stderr)
        return 2
    other_env = None
    if args.mesa_root:
        try:
            other_env = mesa_environment(args.mesa_root)
        except FileNotFoundError as exc:
            print(f"grader.robustness: {exc}", file=sys.stderr)
            return 2
    worker = start_worker()
    other = start_worker(other_env) if other_env else None
    doc: dict[str, Any] = {"assignments": {}}
    bad = 0
    try:
        for n in names:
            sources = solution_sources(course, n)
            if not args.no_corpus:
                sources.update(corpus_sources(n, corpus, course.shader_files(n)))
            out = run(worker, course, n, sources, args.perturbation)
            doc["renderer"] = out.renderer
            results = list(out.results)
            if other is not None:
                cm = cross_mesa(worker, other, course, n, sources)
                doc["other_renderer"] = cm.renderer
                results += cm.results
            rows = summarise(results)
            bad += sum(r["correct_failed"] for r in rows)
            doc["assignments"][n] = {"summary": rows, "results": [r._asdict() for r in results],
                                     "build_errors": out.build_errors}
            print(format_table(n, rows))
            for v, e in out.build_errors.items():
                print(f"  {v}: did not build: {e}")
    finally:
        worker.close()
        if other is not None:
            other.close()
    print(f"renderer: {doc.get('renderer')}" + (f"; other: {doc['other_renderer']}" if other else ""))
    if args.json:
        args.json.write_text(json.dumps(doc, indent=1) + "\n")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
