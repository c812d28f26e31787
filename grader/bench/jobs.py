"""Worker-side bench jobs (run inside a grader.sandbox.Worker: every GL call happens here).

Each job returns its own typed result (seconds, scores, verdicts: grader/bench/results.py); the parent turns
them into bench.csv, the plot and summary.md. Times are ``time.perf_counter`` medians over ``repeats`` runs of
the same work in the same worker.
"""

from __future__ import annotations

import dataclasses
import statistics
import time
from typing import Any

import numpy as np

from .. import compare as cmp
from ..gl import BuildError
from ..draw import forget_mesh, mesh_for, render_scene
from ..grading import Sources, best_variant, build_program, compare_renders, grade_assignment, score_compared
from ..jobs import assignment_for, store_for
from ..refstore import ReferenceStore, solution_files
from ..planner import plan_scene
from ..rule import Rule, Scores
from ..course.model import MeshSpec, variant_names
from ..workerstate import AssignmentKey, BenchReference, BenchReferenceKey
from .results import (CompileErrorTiming, GradeTiming, ResolutionRow, Saving, ScenesRow, SceneTiming, Sweep,
                      TextureCost, TextureTiming, TrianglesRow, TruthScore)

TRUTH_MAX_SIZE = 2048  # the largest supersampled render (a 2048^2 float readback is 64 MB)
SKIMAGE_GAUSS = dict(gaussian_weights=True, sigma=1.5, use_sample_covariance=False, data_range=1.0)
SKIMAGE_UNIFORM7 = dict(win_size=7, data_range=1.0)  # scikit-image's defaults: 7x7 uniform, sample covariance


def _median(xs):
    return float(statistics.median(xs)) if xs else 0.0


def at_resolution(scene, size: int | None, msaa: int | None = None):
    """The scene drawn at size x size (same camera; square scenes keep their aspect) and MSAA."""
    changes: dict[str, Any] = {}
    if size is not None and tuple(scene.resolution) != (size, size):
        changes["resolution"] = (int(size), int(size))
    if msaa is not None and msaa != scene.msaa:
        changes["msaa"] = int(msaa)
    return dataclasses.replace(scene, **changes) if changes else scene


def _draw(renderer, program, scene, float_target: bool = True):
    return render_scene(renderer, program, scene, detect_nonfinite=float_target)


def _solution_program(state, course, assignment: str):
    """The solution built from its files' text as is (the bench times it; grading prepares its source first)."""
    key = AssignmentKey(course, assignment)
    if key not in state.bench_solutions:
        vert, frag = solution_files(course.solutions_dir, assignment, files=course.shader_files(assignment))
        state.bench_solutions[key] = state.renderer.build(vert.read_text(), frag.read_text())
    return state.bench_solutions[key]


def _reference(state, course, scene, factor: int = 1) -> BenchReference:
    """The solution's render of ``scene`` (at ``factor`` x its resolution, box-downsampled), cached,
    with its compare.reference_stats when ``factor`` is 1 (as a grading worker keeps them; the
    truth renders are compared without: at 1024^2 stats take 84 MB, and a worker holding them for
    every render ran out of its 4 GB of address space). A new assignment drops the previous one's."""
    key = BenchReferenceKey(course, scene.assignment, scene.name, tuple(scene.resolution), scene.msaa, factor)
    kept = state.bench_references
    if key not in kept:
        for old in [k for k in kept if (k.course, k.assignment) != (course, scene.assignment)]:
            del kept[old]
        prog = _solution_program(state, course, scene.assignment)
        image, coverage = _render_downsampled(state.renderer, prog, scene, factor)
        stats = cmp.reference_stats(image, scene.thresholds) if factor == 1 else None
        kept[key] = BenchReference(image, coverage, stats)
    return kept[key]


def box_downsample(color: np.ndarray, coverage: np.ndarray, factor: int):
    """Mean over factor x factor blocks (a box filter): the supersampled "truth" image."""
    h, w = coverage.shape
    c = np.nan_to_num(color, nan=0.0, posinf=1.0, neginf=0.0).clip(0, 1)
    c = c.reshape(h // factor, factor, w // factor, factor, 3).mean(axis=(1, 3))
    cov = coverage.reshape(h // factor, factor, w // factor, factor).mean(axis=(1, 3)) >= 0.5
    return c.astype(np.float32), cov


def _render_downsampled(renderer, program, scene, factor: int):
    if factor == 1:
        frame = _draw(renderer, program, scene)
        return cmp.quantize(frame.color), frame.coverage
    w, h = scene.resolution
    big = dataclasses.replace(scene, resolution=(w * factor, h * factor), msaa=0)
    frame = _draw(renderer, program, big)
    color, coverage = box_downsample(frame.color, frame.coverage, factor)
    return cmp.quantize(color), coverage


def compare_config(config: dict, image, coverage, ref, ref_cov, thresholds, stats=None) -> Scores:
    """(ssim, failing_fraction) under a bench configuration's comparison, for the scene's Rule to judge.

    ``impl`` ours | skimage; ``region`` True (object region) | False (full frame);
    ``window`` gauss11 (sigma 1.5, what we ship) | uniform7 (scikit-image's default).
    The tolerance gate is the same in every configuration; over the full frame its
    failing fraction is taken over all pixels, as a naive grader would.
    """
    if config["impl"] == "ours" and config["region"] and config["window"] == "gauss11":
        r = cmp.compare(image, coverage, ref, ref_cov, thresholds, stats=stats)
        return Scores(r.ssim, r.failing_fraction)
    if config["region"]:
        region = cmp.object_region(coverage, ref_cov)
    else:
        region = np.ones(coverage.shape, bool)
    n = int(np.count_nonzero(region))
    if n == 0:
        return Scores(1.0, 0.0)
    rows, cols = cmp._bbox(region, max(5, thresholds.shift_radius))
    a, b, rr = image[rows, cols], ref[rows, cols], region[rows, cols]
    failing = cmp.failing_pixels(a, b, shift_radius=thresholds.shift_radius, tolerance=thresholds.tolerance / 255.0)
    fraction = int(np.count_nonzero(failing & rr)) / n
    if config["impl"] == "ours":
        ssim = cmp.structural_similarity(image, ref, region)
    else:
        from skimage.metrics import structural_similarity as sk

        kw = SKIMAGE_GAUSS if config["window"] == "gauss11" else SKIMAGE_UNIFORM7
        if config["region"]:
            _, smap = sk(a, b, channel_axis=-1, full=True, **kw)
            ssim = float(smap.mean(axis=2)[rr].mean())
        else:
            ssim = float(sk(image, ref, channel_axis=-1, **kw))
    return Scores(ssim, fraction)


def sweep_case(state, progress, course, assignment: str, vertex: str, fragment: str, configs: list, repeats: int = 1,
               truth_factor: int = 0, max_scenes: int | None = None) -> Sweep:
    """One submission (a corpus case) under every configuration: scores, verdicts and timings.

    The program is compiled once; ``compile`` and ``first_draw`` (llvmpipe's JIT on the
    first draw: first render minus a repeat of it) are per program. With
    ``truth_factor`` every scene is also rendered at that multiple of each configuration's
    resolution (capped at TRUTH_MAX_SIZE) and box-downsampled, for student and reference:
    the "truth" score (our SSIM on the object region) the configuration's score deviates
    from, at the configuration's own resolution.
    """
    r = state.renderer
    a = assignment_for(state, course, assignment)
    scenes = a.scenes[:max_scenes] if max_scenes else a.scenes
    progress(f"compiling {assignment}")
    t0 = time.perf_counter()
    try:
        program = r.build(vertex, fragment)
    except BuildError as exc:
        return Sweep(build_error=exc.log[:300])
    out = Sweep(compile=time.perf_counter() - t0)
    try:
        first = scenes[0]
        t0 = time.perf_counter()
        _draw(r, program, first)
        t_first = time.perf_counter() - t0
        t0 = time.perf_counter()
        _draw(r, program, first)
        out.first_draw = max(t_first - (time.perf_counter() - t0), 0.0)

        def truth_at(size: int) -> dict[str, TruthScore]:
            """Scores of 4x supersampled renders (2x above 512: at most 2048 x 2048) at this resolution."""
            key = str(size)
            if key not in out.truth:
                factor = max(1, min(truth_factor, TRUTH_MAX_SIZE // size))
                out.truth[key] = {}
                for scene in scenes:
                    progress(f"truth render {scene.name} at {size}x{size}")
                    sc = at_resolution(scene, size, 0)
                    ref, ref_cov, _ = _reference(state, course, sc, factor)
                    img, cov = _render_downsampled(r, program, sc, factor)
                    res = cmp.compare(img, cov, ref, ref_cov, sc.thresholds)
                    out.truth[key][scene.name] = TruthScore(res.ssim, Rule.of(sc).passes(res), factor)
            return out.truth[key]

        for config in configs:
            rows = {}
            truth: dict[str, TruthScore] = truth_at(config["resolution"]) if truth_factor else {}
            for scene in scenes:
                progress(f"{config['name']} {scene.name}")
                sc = at_resolution(scene, config["resolution"], config["msaa"])
                ref, ref_cov, stats = _reference(state, course, sc)
                draws, reads, compares = [], [], []
                for _ in range(max(1, config.get("repeats") or repeats)):
                    frame = _draw(r, program, sc)
                    draws.append(frame.timings["draw"])
                    reads.append(frame.timings["readback"])
                    t0 = time.perf_counter()
                    image = cmp.quantize(frame.color)
                    scores = compare_config(config, image, frame.coverage, ref, ref_cov, sc.thresholds, stats)
                    nonfinite = int(np.count_nonzero(cmp.nonfinite_pixels(frame.color) & frame.coverage))
                    compares.append(time.perf_counter() - t0)
                rows[scene.name] = SceneTiming(scores.ssim, scores.failing_fraction,
                                               Rule.of(sc).passes(scores, nonfinite), _median(draws), _median(reads),
                                               _median(compares),
                                               truth[scene.name].ssim if scene.name in truth else None)
            out.configs[config["name"]] = rows
    finally:
        r.release(program)
    return out


def naive_grade(state, progress, course, assignment: str, sources: Sources, compile_per_scene: bool = True,
                upload_per_scene: bool = True, full_frame: bool = True, use_skimage: bool = True) -> GradeTiming:
    """The straightforward loop a first grader would write, for the target ratio.

    Per scene: compile and link the program, upload the mesh (new buffers and vertex
    array), draw, read back, compare the full frame with scikit-image's SSIM (Gaussian
    window, the same settings as ours) beside the same tolerance gate. References come
    from the same stored PNGs (loaded once: both sides share that). Each flag turns one
    of those choices off, so the bench can say what each optimisation saves.
    """
    r = state.renderer
    a = assignment_for(state, course, assignment)
    store = store_for(state, course)
    config = {"impl": "skimage" if use_skimage else "ours", "region": not full_frame, "window": "gauss11"}
    t_start = time.perf_counter()
    phases = {"compile": 0.0, "render": 0.0, "compare": 0.0, "upload": 0.0}
    verdicts: dict[str, bool | None] = {}
    program = None
    try:
        for scene in a.scenes:
            t0 = time.perf_counter()
            if program is None or compile_per_scene:
                if program is not None:
                    r.release(program)
                program, _ = build_program(r, a, sources)
                if program is None:
                    return GradeTiming(time.perf_counter() - t_start, phases, {})
            phases["compile"] += time.perf_counter() - t0
            if upload_per_scene:
                t0 = time.perf_counter()
                r.drop_mesh(scene.mesh.key())
                phases["upload"] += time.perf_counter() - t0
            frame = _draw(r, program, scene)
            phases["render"] += frame.timings["draw"] + frame.timings["readback"]
            t0 = time.perf_counter()
            image = cmp.quantize(frame.color)
            ref, ref_cov = store.get(scene)
            scores = compare_config(config, image, frame.coverage, ref, ref_cov, scene.thresholds)
            verdicts[scene.name] = Rule.of(scene).passes(scores)  # a naive grader looks for no NaN
            phases["compare"] += time.perf_counter() - t0
    finally:
        if program is not None:
            r.release(program)
    return GradeTiming(time.perf_counter() - t_start, phases, verdicts)


def fast_grade(state, progress, course, assignment: str, sources: Sources) -> GradeTiming:
    """The shipped path (grading.grade_assignment, no document cache), timed the same way."""
    a = assignment_for(state, course, assignment)
    store = store_for(state, course)
    t0 = time.perf_counter()
    outcome = grade_assignment(state.renderer, a, sources, store)
    seconds = time.perf_counter() - t0
    return GradeTiming(seconds, outcome.result.timings or {}, {s.name: s.passed for s in outcome.result.scenes})


class _Replicated:
    """References for a scene list built by replicating scenes (scene name -> base scene)."""

    def __init__(self, store, base: dict):
        self.store, self.base = store, base

    def get(self, scene, variant=None):
        return self.store.get(self.base[scene.name], variant)

    def stats(self, scene, variant=None):
        return self.store.stats(self.base[scene.name], variant)

    def same_as_model(self, scene, variant):
        return self.store.same_as_model(self.base[scene.name], variant)


def scenes_scaling(state, progress, course, assignment: str, sources: Sources, counts: list,
                   repeats: int = 3) -> list[ScenesRow]:
    """Grading time of one submission against the number of scenes (the assignment's scenes, repeated)."""
    a = assignment_for(state, course, assignment)
    store = store_for(state, course)
    rows = []
    for n in counts:
        scenes, base = [], {}
        for i in range(n):
            s = a.scenes[i % len(a.scenes)]
            copy = dataclasses.replace(s, name=f"{s.name}_{i}")
            scenes.append(copy)
            base[copy.name] = s
        replicated = dataclasses.replace(a, scenes=tuple(scenes))
        refs = _Replicated(store, base)
        times = []
        for _ in range(repeats):
            progress(f"{n} scenes")
            t0 = time.perf_counter()
            grade_assignment(state.renderer, replicated, sources, refs)
            times.append(time.perf_counter() - t0)
        rows.append(ScenesRow(n, _median(times)))
    return rows


def triangles_scaling(state, progress, course, assignment: str, counts: list, size: int = 256,
                      repeats: int = 3) -> list[TrianglesRow]:
    """Render + readback time of the solution on a UV sphere of growing triangle count."""
    a = assignment_for(state, course, assignment)
    base = a.scenes[0]
    prog = _solution_program(state, course, assignment)
    rows = []
    for target in counts:
        # a UV sphere of s stacks and 2s slices has 2 * s * 2s triangles (poles included)
        stacks = max(2, int(round((target / 4) ** 0.5)))
        spec = MeshSpec("uv_sphere", (("slices", 2 * stacks), ("stacks", stacks)))
        scene = dataclasses.replace(base, mesh=spec, resolution=(size, size), msaa=0)
        progress(f"{target} triangles")
        _draw(state.renderer, prog, scene)  # upload once, JIT, warm
        draws, reads = [], []
        for _ in range(repeats):
            f = _draw(state.renderer, prog, scene)
            draws.append(f.timings["draw"])
            reads.append(f.timings["readback"])
        tris = mesh_for(scene).triangle_count
        state.renderer.drop_mesh(spec.key())
        forget_mesh(spec.key())  # a million-triangle mesh is not kept for later jobs
        rows.append(TrianglesRow(tris, _median(draws), _median(reads)))
    return rows


def resolution_scaling(state, progress, course, assignment: str, vertex: str, fragment: str, sizes: list,
                       repeats: int = 3) -> list[ResolutionRow]:
    """Render, readback and compare time of one scene against the render resolution."""
    a = assignment_for(state, course, assignment)
    program = state.renderer.build(vertex, fragment)
    rows = []
    try:
        for size in sizes:
            scene = at_resolution(a.scenes[0], size, 0)
            ref, ref_cov, stats = _reference(state, course, scene)
            _draw(state.renderer, program, scene)
            draws, reads, compares = [], [], []
            for _ in range(repeats):
                progress(f"{size}x{size}")
                f = _draw(state.renderer, program, scene)
                draws.append(f.timings["draw"])
                reads.append(f.timings["readback"])
                t0 = time.perf_counter()
                cmp.compare(cmp.quantize(f.color), f.coverage, ref, ref_cov, scene.thresholds, stats=stats)
                compares.append(time.perf_counter() - t0)
            rows.append(ResolutionRow(size * size, size, _median(draws), _median(reads), _median(compares)))
    finally:
        state.renderer.release(program)
    return rows


def skip_savings(state, progress, course, assignment: str, student: Sources, repeats: int = 5) -> list[Saving]:
    """What each in-worker skip saves: (name, seconds with the skip, seconds without, unit)."""
    r = state.renderer
    a = assignment_for(state, course, assignment)
    store = store_for(state, course)
    rows: list[Saving] = []
    program, _ = build_program(r, a, student)
    if program is None:
        raise RuntimeError("the bench's student program does not build")
    try:
        scene = a.scenes[0]

        def timed(f):
            f()
            ts = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                f()
                ts.append(time.perf_counter() - t0)
            return _median(ts)

        # planner: RGBA8 target where no NaN/Inf detection is needed, against float RGBA32F
        for size in (256, 1024):
            sc = at_resolution(scene, size, 0)
            with_skip = timed(lambda: _draw(r, program, sc, float_target=False))
            without = timed(lambda: _draw(r, program, sc, float_target=True))
            rows.append(Saving(f"planner: RGBA8 target instead of float, {size}x{size} render+readback", with_skip,
                         without, "per scene"))

        # planner + program state: unchanged uniforms are not rewritten
        uniforms = scene.uniforms()
        plan = plan_scene(scene, mesh_for(scene), program.uniforms, program.attributes)

        def upload(clear: bool):
            if clear:
                program.uploaded.clear()
            r.set_uniforms(program, plan, uniforms)

        rows.append(Saving("uniform upload: unchanged values not rewritten", timed(lambda: upload(False)),
                     timed(lambda: upload(True)), "per scene"))

        # comparison: reference moments kept per worker; identical crops skip the filters
        ref, ref_cov = store.get(scene)
        frame = _draw(r, program, scene)
        # shifted by a pixel: a render that differs everywhere a little, as a student's does
        image, coverage = np.roll(cmp.quantize(frame.color), 1, axis=1), np.roll(frame.coverage, 1, axis=1)
        stats = store.stats(scene)
        rows.append(Saving("compare: reference SSIM moments reused", timed(
            lambda: cmp.compare(image, coverage, ref, ref_cov, scene.thresholds, stats=stats)), timed(
            lambda: cmp.compare(image, coverage, ref, ref_cov, scene.thresholds)), "per scene"))
        region = cmp.object_region(ref_cov, ref_cov)

        def filters_on_identical():
            cmp.failing_pixels(ref, ref, shift_radius=1, tolerance=3 / 255)
            cmp.structural_similarity(ref, ref, region)

        rows.append(Saving("compare: identical crops skip the filters (a matching render)", timed(
            lambda: cmp.compare(ref, ref_cov, ref, ref_cov, scene.thresholds)), timed(filters_on_identical),
            "per scene"))
        rows.append(Saving("compare: object region only, against the full frame (skimage)", timed(
            lambda: compare_config({"impl": "skimage", "region": True, "window": "gauss11"}, image,
                                   coverage, ref, ref_cov, scene.thresholds)), timed(
            lambda: compare_config({"impl": "skimage", "region": False, "window": "gauss11"}, image,
                                   coverage, ref, ref_cov, scene.thresholds)), "per scene"))
        # accepted variants: compared only where the model's reference does not match exactly, against every time
        names = variant_names(a)
        if names:
            drawn = [[_draw(r, program, render) for render in sc.renders] for sc in a.scenes]
            refs = {v: [[store.get(render, v) for render in sc.renders] for sc in a.scenes] for v in (None, *names)}

            def compare_all(always: bool):
                for k, sc in enumerate(a.scenes):
                    compared = compare_renders(sc, drawn[k], refs[None][k], store)
                    scored = score_compared(sc, compared)
                    if not always:  # what grading does: grading.best_variant
                        best_variant(a, sc, drawn[k], store, compared, scored, [])
                        continue
                    for v in names:
                        score_compared(sc, compare_renders(sc, drawn[k], refs[v][k], store, v))

            rows.append(Saving(f"accepted variants: compared only where the model's reference does not match exactly "
                         f"({len(names)} variant(s), {len(a.scenes)} scenes, a shader written like the model)",
                         timed(lambda: compare_all(False)), timed(lambda: compare_all(True)), "per assignment"))
    finally:
        r.release(program)

    # stored references against rendering them from the solution at grading time
    def load_all(render: bool):
        if render:  # a store with no stored images: every reference is rendered from the solution
            s = ReferenceStore(course.solutions_dir / "__no_stored_images__", course.solutions_dir,
                               lambda sc, variant=None: _render_downsampled(
                                   r, _solution_program(state, course, sc.assignment), sc, 1),
                               course.shader_files)
        else:
            s = ReferenceStore(course.images_dir, course.solutions_dir, files=course.shader_files)
        for sc in a.scenes:
            s.get(sc)

    rows.append(Saving(f"references: stored PNGs instead of rendering ({len(a.scenes)} scenes)",
                 timed(lambda: load_all(False)), timed(lambda: load_all(True)), "per assignment"))
    return rows


def compile_error_grade(state, progress, course, assignment: str, sources: Sources) -> CompileErrorTiming:
    t0 = time.perf_counter()
    outcome = grade_assignment(state.renderer, assignment_for(state, course, assignment), sources,
                               store_for(state, course))
    return CompileErrorTiming(time.perf_counter() - t0, outcome.result.status.value)


# --- textures (issue 12): a textured scene's cost, and textures uploaded once per worker -------------

def _sampled_textures(assignment) -> set:
    """Digests of the textures the assignment's sampler uniforms bind, over all its renders."""
    names = {d.value.field for d in assignment.interface.declarations if d.type.base == "sampler"}
    return {t.digest for s in assignment.scenes for r in s.renders for n, t in r.textures if n in names}


def texture_cost(state, progress, course, textured: str, plain: str, repeats: int = 9) -> TextureCost:
    """The first scene of ``textured`` drawn by its solution against the same scene (mesh, model, camera,
    resolution) drawn untextured by ``plain``'s solution with ``plain``'s lights and material: medians of
    render + readback and of render + readback + compare (against the render shifted by a pixel, as a
    student's differs), measured alternately. First ``textured``'s solution is graded twice in this (fresh)
    worker, counting the texture uploads (``Renderer.stats["texture_uploads"]``) each time: a worker uploads
    a texture on first use and reuses it, so the first grading uploads each distinct texture once, the
    second and the timed renders none."""
    r = state.renderer
    ta, pa = assignment_for(state, course, textured), assignment_for(state, course, plain)
    tex_scene = ta.scenes[0].renders[0]
    plain_scene = dataclasses.replace(pa.scenes[0].renders[0], mesh=tex_scene.mesh, transform=tex_scene.transform,
                                      camera=tex_scene.camera, resolution=tex_scene.resolution, msaa=tex_scene.msaa,
                                      background=tex_scene.background)
    vert, frag = solution_files(course.solutions_dir, textured, files=ta.files)
    sources = Sources(vert.read_bytes(), frag.read_bytes(), *ta.files)
    store = store_for(state, course)
    gradings = []
    for _ in range(2):
        before = r.stats["texture_uploads"]
        outcome = grade_assignment(r, ta, sources, store)
        gradings.append({"uploads": r.stats["texture_uploads"] - before,
                         "passed": all(s.passed for s in outcome.result.scenes)})
    uploads_before = r.stats["texture_uploads"]
    progs = {"textured": (_solution_program(state, course, textured), tex_scene),
             "plain": (_solution_program(state, course, plain), plain_scene)}
    refs = {}
    times: dict[str, dict[str, list[float]]] = {k: {"render": [], "total": []} for k in progs}
    for k, (prog, scene) in progs.items():
        frame = _draw(r, prog, scene, float_target=False)
        image, coverage = cmp.quantize(frame.color), frame.coverage
        refs[k] = (image, coverage, cmp.reference_stats(image, scene.thresholds),
                   np.roll(image, 1, axis=1), np.roll(coverage, 1, axis=1))
    for _ in range(repeats):
        for k, (prog, scene) in progs.items():
            ref, ref_cov, stats, shifted, shifted_cov = refs[k]
            t0 = time.perf_counter()
            _draw(r, prog, scene, float_target=False)
            t1 = time.perf_counter()
            cmp.compare(shifted, shifted_cov, ref, ref_cov, scene.thresholds, stats=stats)
            t2 = time.perf_counter()
            times[k]["render"].append(t1 - t0)
            times[k]["total"].append(t2 - t0)
    uploads_timing = r.stats["texture_uploads"] - uploads_before
    timed = {k: TextureTiming(textured if k == "textured" else plain, tex_scene.label, list(tex_scene.resolution),
                              _median(v["render"]), _median(v["total"])) for k, v in times.items()}
    return TextureCost(timed["textured"], timed["plain"], repeats=repeats, uploads_timing=uploads_timing,
                       distinct_textures=len(_sampled_textures(ta)), scenes=sum(len(s.renders) for s in ta.scenes),
                       uploads_first=gradings[0]["uploads"], uploads_second=gradings[1]["uploads"],
                       solution_passed=all(g["passed"] for g in gradings),
                       texture_uploads_total=r.stats["texture_uploads"],
                       ratio_render=timed["textured"].render_s / timed["plain"].render_s,
                       ratio_total=timed["textured"].total_s / timed["plain"].total_s)
