"""The bench verb's work: drive the worker jobs (grader/bench/jobs.py), aggregate, write the files.

The parent creates no GL context: every render happens in a :class:`grader.sandbox.Worker`
(or in the workers of ``grader grade`` for the --jobs curve).
"""

from __future__ import annotations

import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar, cast

from .. import jobs as grading_jobs
from ..course import Course
from . import jobs as bench_jobs
from .report import write_outputs
from .results import TextureCost

if TYPE_CHECKING:
    from ..sandbox import Job

T = TypeVar("T")

EXIT_OK, EXIT_UNUSABLE = 0, 2
# pyproject.toml's bench extra, imported only inside the bench's functions: requirements.txt (a grading
# image's dependencies) lacks them, so grading never needs them (tests/test_bench_dependencies.py)
BENCH_EXTRA = {"skimage": "scikit-image", "matplotlib": "matplotlib"}
DEFAULT = "default_256_msaa0_ours_region"
WATCH_SAVES = {"smoke": 3, "quick": 9, "full": 15}  # timed saves, alternating a passing and a failing version


class BenchError(Exception):
    """The bench cannot go on (no GL, a worker job failed); the message says why."""


def config(name, resolution, msaa=0, impl="ours", region=True, window="gauss11", heavy=False,
           repeats=None) -> dict:
    """``heavy``: measured on the timing cases only (--quick: once, on the first case); the row's
    ``cases`` says on how many."""
    return {"name": name, "resolution": resolution, "msaa": msaa, "impl": impl, "region": region, "window": window,
            "heavy": heavy, "repeats": repeats}


def sweep_configs(profile: str) -> list:
    if profile == "smoke":
        return [config("ours_64", 64), config("ours_128", 128), config("skimage_full_128", 128, impl="skimage",
                                                                         region=False)]
    sizes = (64, 128, 256, 512, 1024)
    out = []
    quick = profile == "quick"
    for s in sizes:
        heavy = s >= 512  # 512 and 1024 (and their 2048^2 truth renders) on the timing cases only
        out.append(config(DEFAULT if s == 256 else f"ours_{s}_msaa0", s, heavy=heavy,
                          repeats=1 if heavy and quick else None))
    for s in ((256,) if quick else (128, 256)):
        out.append(config(f"ours_{s}_msaa4", s, msaa=4))
    out += [config("ours_full_frame_256", 256, region=False),
            config("skimage_region_256", 256, impl="skimage"),
            config("skimage_full_256", 256, impl="skimage", region=False),
            config("skimage_uniform7_region_256", 256, impl="skimage", window="uniform7")]
    if profile == "full":
        out.append(config("skimage_full_512", 512, impl="skimage", region=False, heavy=True))
    return out


@dataclass
class Profile:
    name: str
    course: Course  # what is benched: its assignments, solutions, references (every bench job gets it)
    assignments: tuple
    cases_per_assignment: tuple  # (mistakes, correct); None = all
    repeats: int
    timing_cases: int  # cases per assignment whose timings are repeated
    truth_factor: int
    max_scenes: int | None
    triangles: tuple
    sizes: tuple
    scene_counts: tuple
    submissions: tuple
    ratio_repeats: int


def profile_for(name: str, course: Course) -> Profile:
    """The bench's three sizes over the course's assignments (smoke: the first one only)."""
    assignments = tuple(course.names())
    return {
        "smoke": Profile("smoke", course, assignments[:1], (1, 1), 1, 1, 2, 2, (1_000, 4_000), (64, 128), (1, 2), (2,), 1),
        "quick": Profile("quick", course, assignments, (2, 1), 3, 1, 4, None, (1_000, 10_000, 100_000, 1_000_000),
                         (64, 128, 256, 512, 1024), (1, 2, 4, 8, 16), (4, 8, 16, 32), 2),
        "full": Profile("full", course, assignments, (None, None), 3, 1, 4, None,
                        (1_000, 4_000, 16_000, 64_000, 256_000, 1_000_000), (64, 128, 256, 512, 1024),
                        (1, 2, 4, 8, 16, 32), (4, 8, 16, 32), 3),
    }[name]


# --- inputs ---------------------------------------------------------------------------------------

@dataclass
class Case:
    assignment: str
    name: str
    correct: bool
    vertex: str
    fragment: str


def load_cases(corpus: Path, assignment: str, course: Course | None = None) -> list[Case]:
    """The corpus cases of one assignment that can be read (grader/corpus.py); [] when absent.

    A case that cannot be read is skipped with a message naming its file: the corpus is
    another engineer's work in progress, the bench uses whatever exists. ``course``: whose ``files:`` name the
    cases' shaders (shader.vert and shader.frag where None).
    """
    from ..corpus import usable_cases
    from ..course.model import DEFAULT_FILES

    def skipped(message: str) -> None:
        print(f"grader bench: skipping {message}", file=sys.stderr)

    return [Case(assignment, c.name, c.correct, c.vertex.decode("utf-8", "replace"), c.fragment.decode("utf-8", "replace"))
            for c in usable_cases(assignment, Path(corpus), warn=skipped,
                                  files=course.shader_files(assignment) if course else DEFAULT_FILES)]


def pick(cases: list[Case], counts: tuple) -> list[Case]:
    mistakes = [c for c in cases if not c.correct]
    correct = [c for c in cases if c.correct]
    n_m, n_c = counts

    def spread(xs, n):
        if n is None or len(xs) <= n:
            return xs
        step = len(xs) / n
        return [xs[int(i * step)] for i in range(n)]

    return spread(mistakes, n_m) + spread(correct, n_c)


def solution_sources(course: Course, assignment: str):
    from ..grading import Sources
    from ..refstore import solution_files

    files = course.shader_files(assignment)
    vert, frag = solution_files(course.solutions_dir, assignment, files=files)
    return Sources(vert.read_bytes(), frag.read_bytes(), *files)


# --- worker calls -----------------------------------------------------------------------------------

class Runner:
    """Calls jobs in one worker: ``runner(bench_jobs.sweep_case, ...)`` a bench job (grader/bench/jobs.py), which gets
    ``course=`` too; ``runner.call(job, ...)`` any other job with the arguments given. A job that does not
    return is a BenchError."""

    def __init__(self, course: Course):
        from ..sandbox import Worker

        self.course = course
        self.worker = Worker(recycle_after=10 ** 6)

    def __call__(self, job: Job[T], timeout: float = 900.0, **kwargs) -> T:
        return self.call(job, timeout, course=self.course, **kwargs)

    def call(self, job: Job[T], timeout: float = 900.0, **kwargs) -> T:
        result = self.worker.call(job, timeout=timeout, **kwargs)
        if result.status != "ok":
            raise BenchError(f"bench job {job.__name__} {result.status}: {result.detail.strip()[:400]}")
        return cast(T, result.value)  # status ok: the job's own value

    def close(self):
        self.worker.close()


def _med(xs):
    xs = [x for x in xs if x is not None]
    return float(statistics.median(xs)) if xs else float("nan")


def loglog_slope(xs, ys) -> float:
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx else float("nan")


# --- the parts --------------------------------------------------------------------------------------

def run_sweep(call, profile: Profile, corpus: Path, log) -> tuple[list, dict]:
    configs = sweep_configs(profile.name)
    # per configuration: the lists of seconds and SSIM deviations, and the counts
    per_config: dict[str, dict[str, Any]] = {
        c["name"]: {"compile": [], "first_draw": [], "draw": [], "readback": [], "compare": [],
                    "mistakes_passed": 0, "correct_failed": 0, "cases": 0, "ssim_dev": []}
        for c in configs}
    info: dict[str, Any] = {"cases": 0, "corpus": str(corpus), "corpus_found": False}
    first = True  # --quick runs its heavy configurations on the first case only
    for assignment in profile.assignments:
        cases = pick(load_cases(corpus, assignment, profile.course), profile.cases_per_assignment)
        if cases:
            info["corpus_found"] = True
        else:
            # no corpus: the reference solution alone still gives timings and the SSIM error
            src = solution_sources(profile.course, assignment)
            cases = [Case(assignment, "reference_solution", True, src.vertex.decode(), src.fragment.decode())]
        for i, case in enumerate(cases):
            log(f"sweep {assignment}/{case.name} ({i + 1}/{len(cases)})")
            timing = i < profile.timing_cases
            res = call(bench_jobs.sweep_case, assignment=assignment, vertex=case.vertex, fragment=case.fragment,
                       configs=[c for c in configs if not c["heavy"] or (first if profile.name == "quick" else timing)],
                       repeats=profile.repeats if timing else 1,
                       truth_factor=profile.truth_factor, max_scenes=profile.max_scenes)
            first = False
            if res.build_error is not None:
                print(f"grader bench: {assignment}/{case.name} does not build; left out", file=sys.stderr)
                continue
            info["cases"] += 1
            for c in configs:
                rows = res.configs.get(c["name"])
                if rows is None:
                    continue
                agg = per_config[c["name"]]
                n = len(rows)
                agg["compile"].append(res.compile / n)  # one build per assignment, shared by its scenes
                agg["first_draw"].append(res.first_draw / n)
                for scene, row in rows.items():
                    agg["draw"].append(row.draw)
                    agg["readback"].append(row.readback)
                    agg["compare"].append(row.compare)
                    if row.truth_ssim is not None:
                        agg["ssim_dev"].append(abs(row.ssim - row.truth_ssim))
                passed = all(row.passed for row in rows.values())
                agg["cases"] += 1
                if case.correct and not passed:
                    agg["correct_failed"] += 1
                if not case.correct and passed:
                    agg["mistakes_passed"] += 1
    rows = []
    for c in configs:
        agg = per_config[c["name"]]
        parts = {k: _med(agg[k]) for k in ("compile", "first_draw", "draw", "readback", "compare")}
        errors = agg["mistakes_passed"] + agg["correct_failed"]
        rows.append({
            "config": c["name"], "resolution": c["resolution"], "msaa": c["msaa"], "impl": c["impl"],
            "region": "object" if c["region"] else "full_frame", "window": c["window"],
            "time_per_scene_s": sum(parts.values()),
            "compile_s": parts["compile"], "first_draw_s": parts["first_draw"], "render_s": parts["draw"],
            "readback_s": parts["readback"], "compare_s": parts["compare"],
            "error": (errors / agg["cases"]) if info["corpus_found"] and agg["cases"] else _med(agg["ssim_dev"]),
            "verdict_errors": errors if info["corpus_found"] else "", "cases": agg["cases"],
            "mistakes_passed": agg["mistakes_passed"] if info["corpus_found"] else "",
            "correct_failed": agg["correct_failed"] if info["corpus_found"] else "",
            "ssim_error": _med(agg["ssim_dev"]),
            "ssim_error_p90": (sorted(agg["ssim_dev"])[int(0.9 * (len(agg["ssim_dev"]) - 1))]
                               if agg["ssim_dev"] else float("nan")),
        })
    info["error_kind"] = "verdict error rate on the corpus" if info["corpus_found"] else "median |SSIM - truth|"
    return rows, info


def run_ratio(call, profile: Profile, log) -> dict:
    """The shipped path against the straightforward loop, full reference submission, alternating."""
    fast: list[float] = []
    parts: dict[str, float] = {}
    scenes = 0
    flags = {"naive": {}, "naive_but_compile_once": {"compile_per_scene": False},
             "naive_but_mesh_once": {"upload_per_scene": False},
             "naive_but_region": {"full_frame": False}, "naive_but_our_ssim": {"use_skimage": False}}
    times: dict[str, list[float]] = {k: [] for k in flags}
    log("reference submission: warm-up pass (references loaded, meshes built, shaders in Mesa's cache)")
    for assignment in profile.assignments:
        src = solution_sources(profile.course, assignment)
        call(bench_jobs.fast_grade, assignment=assignment, sources=src)
        call(bench_jobs.naive_grade, assignment=assignment, sources=src)
    for rep in range(profile.ratio_repeats):
        log(f"reference submission: shipped path against the straightforward loop ({rep + 1}/{profile.ratio_repeats})")
        f_total, variant_totals = 0.0, {k: 0.0 for k in flags}
        for assignment in profile.assignments:
            src = solution_sources(profile.course, assignment)
            res = call(bench_jobs.fast_grade, assignment=assignment, sources=src)
            f_total += res.seconds
            if rep == 0:
                scenes += len(res.verdicts)
            for name, kw in flags.items():
                if name != "naive" and rep > 0 and profile.name == "smoke":
                    continue
                r = call(bench_jobs.naive_grade, assignment=assignment, sources=src, **kw)
                variant_totals[name] += r.seconds
                if name == "naive":
                    for k, v in r.phases.items():
                        parts[k] = parts.get(k, 0.0) + v / profile.ratio_repeats
        fast.append(f_total)
        for k, v in variant_totals.items():
            if v:
                times[k].append(v)
    out = {"fast_s": _med(fast), "naive_s": _med(times["naive"]), "scenes": scenes, "naive_phases": parts,
           "variants": {k: _med(v) for k, v in times.items() if v}}
    out["ratio"] = out["fast_s"] / out["naive_s"] if out["naive_s"] else float("nan")
    return out


def _write_students(root: Path, n: int, corpus: Path, course: Course, assignments) -> Path:
    """n student folders, each holding every assignment (correct corpus variants, else the solution)."""
    variants = {}
    for a in assignments:
        ok = [c for c in load_cases(corpus, a, course) if c.correct]
        if not ok:
            src = solution_sources(course, a)
            ok = [Case(a, "solution", True, src.vertex.decode(), src.fragment.decode())]
        variants[a] = ok
    for i in range(n):
        for a in assignments:
            case = variants[a][i % len(variants[a])]
            d = root / f"student{i:03d}" / a
            d.mkdir(parents=True, exist_ok=True)
            vert, frag = course.shader_files(a)
            (d / vert).write_text(case.vertex)
            (d / frag).write_text(case.fragment)
    return root


def _children_cpu() -> float:
    """CPU seconds (user + system) of finished child processes and their waited-for children."""
    import resource

    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def run_jobs_curve(profile: Profile, corpus: Path, work: Path, log) -> list:
    """Wall time of `grader grade` on N submissions with --jobs 1 and 2 (document cache off), and
    of two independent ``--jobs 1`` runs side by side on half of the largest N each: what two
    processes that share nothing get out of this machine's two cores (the ceiling for --jobs 2)."""
    rows = []
    env = dict(os.environ, GRADER_NO_CACHE="1")

    def grade(subs: Path, out: Path, jobs: int) -> subprocess.Popen:
        return subprocess.Popen([sys.executable, "-m", "grader", "--course", str(profile.course.home), "grade",
                                 str(subs), "--out", str(out), "--jobs", str(jobs), "--force"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)

    def timed(runs: list, curve: str, x: int, jobs: int) -> None:
        load, cpu0, t0 = os.getloadavg()[0], _children_cpu(), time.perf_counter()
        procs = [grade(subs, out, jobs) for subs, out in runs]
        for proc, (_, out) in zip(procs, runs):
            _, err = proc.communicate(timeout=1800)
            if proc.returncode not in (0, 1) or not (out / "grades.csv").is_file():
                raise BenchError(f"grader grade failed (exit {proc.returncode}): {err.strip()[-300:]}")
        rows.append({"curve": curve, "x": x, "jobs": jobs, "seconds": time.perf_counter() - t0,
                     "cpu_s": _children_cpu() - cpu0, "load": load})
        for _, out in runs:
            shutil.rmtree(out, ignore_errors=True)

    for n in profile.submissions:
        subs = _write_students(work / f"subs{n}", n, corpus, profile.course, profile.assignments)
        for jobs in (1, 2):
            log(f"grader grade: {n} submissions, --jobs {jobs}")
            timed([(subs, work / f"grades{n}_{jobs}")], "submissions", n, jobs)
    half = max(profile.submissions) // 2
    if half:
        log(f"two independent `grader grade --jobs 1` side by side, {half} submissions each")
        subs = work / f"subs{half}"  # written above when half is one of the counts; graded twice at once
        if not subs.is_dir():
            _write_students(subs, half, corpus, profile.course, profile.assignments)
        timed([(subs, work / "side_out0"), (subs, work / "side_out1")], "side_by_side", 2 * half, 1)
    return rows


def run_cache_savings(course: Course, work: Path, log) -> list:
    """`grader check` of the reference submission: document cache warm against off (same process costs)."""
    import json

    env = dict(os.environ, GRADER_CACHE_DIR=str(work / "doccache"))
    env.pop("GRADER_NO_CACHE", None)  # on for the cold and warm runs, off for the third
    submission = course.solutions_dir  # a correct submission: the solutions folder has one folder per assignment
    if not submission.is_dir():
        return []

    def check(extra_env, tag):
        target = work / f"check_{tag}.json"
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "grader", "--course", str(course.home), "check", str(submission),
                        "--json", str(target)],
                       capture_output=True, text=True, env={**env, **extra_env}, timeout=600)
        wall = time.perf_counter() - t0
        doc = json.loads(target.read_text())
        return wall, sum(a.get("seconds", 0.0) for a in doc["assignments"])

    log("grader check twice: document cache cold, then warm; and with GRADER_NO_CACHE=1")
    check({}, "cold")
    warm_wall, warm_jobs = check({}, "warm")
    off_wall, off_jobs = check({"GRADER_NO_CACHE": "1"}, "off")
    return [("document cache: unchanged rerun (grading jobs, 4 assignments)", warm_jobs, off_jobs, "per submission"),
            ("document cache: unchanged rerun (whole `grader check` process)", warm_wall, off_wall,
             "per submission")]


def run_worker_skips(runner, profile: Profile, corpus: Path, log) -> list:
    from ..grading import Sources

    assignment = profile.assignments[0]
    ok = [c for c in load_cases(corpus, assignment, profile.course) if c.correct]
    student = (Sources(ok[0].vertex.encode(), ok[0].fragment.encode()) if ok else solution_sources(profile.course, assignment))
    log("skips: planner, uniforms, comparison shortcuts, stored references")
    rows = [tuple(r) for r in runner(bench_jobs.skip_savings, assignment=assignment, student=student,
                                   repeats=3 if profile.name == "smoke" else 7)]
    # a program that does not build: nothing is rendered
    assert student.fragment is not None  # both ways above read both files
    broken = Sources(student.vertex, student.fragment + b"\nthis is not glsl;\n")
    t_broken = _med([runner(bench_jobs.compile_error_grade, assignment=assignment, sources=broken).seconds
                     for _ in range(3)])
    t_ok = _med([runner(bench_jobs.fast_grade, assignment=assignment, sources=student).seconds for _ in range(3)])
    rows.append(("compile error: scenes not rendered", t_broken, t_ok, "per assignment"))
    # an absent assignment: no worker job at all, against the round trip that reports it missing
    missing = Sources(None, None, problems=[f"{name}: missing" for name in profile.course.shader_files(assignment)])
    t0 = time.perf_counter()
    for _ in range(5):
        runner.worker.call(grading_jobs.grade, timeout=60, course=profile.course, assignment=assignment,
                           sources=missing)
    rows.append(("absent assignment: no job sent", 0.0, (time.perf_counter() - t0) / 5, "per assignment"))
    return rows


def run_texture_cost(runner, profile: Profile, log) -> TextureCost | None:
    """A textured scene against the same scene untextured, and texture uploads counted (issue 12); in a
    fresh worker, so its first grading uploads every texture and the second shows whether they were reused.
    None where the course has no assignment with textures or none without."""
    course = profile.course
    textured = plain = None
    for name in course.names():
        a = course.load(name)
        has = any(r.textures for s in a.scenes for r in s.renders)
        if has and textured is None and a.scenes[0].renders[0].textures:
            textured = name
        elif not has and plain is None and a.lighting_model and (course.solutions_dir / name).is_dir():
            plain = name
    if textured is None or plain is None or not (course.solutions_dir / textured).is_dir():
        return None
    log(f"textures: {textured} against the same scene untextured ({plain}), uploads counted")
    runner.worker.close()  # a fresh worker: nothing uploaded yet
    return runner(bench_jobs.texture_cost, textured=textured, plain=plain, repeats=5 if profile.name == "smoke" else 15)


def missing_extra() -> list[str]:
    """The bench extra's packages this Python cannot import (a grading image has none of them)."""
    import importlib.util

    return [package for module, package in BENCH_EXTRA.items() if importlib.util.find_spec(module) is None]


def run(args) -> int:
    missing = missing_extra()
    if missing:
        print(f"grader bench: needs the bench extra ({', '.join(missing)} not installed): "
              f"pip install -e '.[bench]' (make bench does)", file=sys.stderr)
        return EXIT_UNUSABLE
    profile = profile_for("smoke" if args.smoke else "quick" if args.quick else "full", args.course)
    out = Path(args.out)
    corpus = Path(args.corpus) if args.corpus else args.course.corpus_dir
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".bench-write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        print(f"grader bench: cannot write to {out}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_UNUSABLE
    started = time.perf_counter()
    load_start = os.getloadavg()[0]

    def log(text):
        print(f"[{time.perf_counter() - started:6.1f} s] {text}", file=sys.stderr, flush=True)

    import signal

    # a TERM (a CI timeout) unwinds like an interrupt, so the work folder and workers are removed
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))
    work = Path(tempfile.mkdtemp(prefix="grader-bench-"))
    try:
        measured = _measure(profile, corpus, work, log)
    except (BenchError, subprocess.TimeoutExpired, OSError) as exc:
        print(f"grader bench: {exc}", file=sys.stderr)
        return EXIT_UNUSABLE
    finally:
        shutil.rmtree(work, ignore_errors=True)
    renderer, rows, info, ratio, scaling, skips, watch = measured
    meta = {"renderer": renderer, "profile": profile.name, "python": platform.python_version(),
            "cpus": os.cpu_count(), "machine": platform.machine(), "seconds": time.perf_counter() - started,
            "default": DEFAULT, "load_start": load_start, "load_end": os.getloadavg()[0], **info}
    slopes = {}
    for curve in sorted({r["curve"] for r in scaling}):
        for jobs in (1, 2):
            pts = sorted((r["x"], r["seconds"]) for r in scaling if r["curve"] == curve and r["jobs"] == jobs)
            if len(pts) >= 2:
                slopes[(curve, jobs)] = loglog_slope([p[0] for p in pts], [p[1] for p in pts])
    write_outputs(out, rows, ratio, scaling, slopes, skips, meta, watch)
    log(f"wrote {out / 'bench.csv'}, {out / 'bench.png'}, {out / 'summary.md'}")
    return EXIT_OK


def _measure(profile: Profile, corpus: Path, work: Path, log):
    runner = Runner(profile.course)
    try:
        renderer = runner.call(grading_jobs.renderer_info)
        log(f"renderer: {renderer}; profile {profile.name}; corpus {corpus}")
        rows, info = run_sweep(runner, profile, corpus, log)
        # a fresh worker for the rest: the sweep keeps references at every resolution (about 1 GB
        # in the full run) and the million-triangle sphere must fit under the worker's memory limit
        runner.worker.close()
        ratio = run_ratio(runner, profile, log)
        log("scaling: triangles, resolution, scenes")
        scaling = [{"curve": "triangles", "x": r.triangles, "jobs": 1, "seconds": r.render_s + r.readback_s}
                   for r in runner(bench_jobs.triangles_scaling, assignment=profile.assignments[0],
                                   counts=list(profile.triangles), repeats=profile.repeats)]
        src = solution_sources(profile.course, profile.assignments[0])
        ok = [c for c in load_cases(corpus, profile.assignments[0], profile.course) if c.correct]
        vert, frag = (ok[0].vertex, ok[0].fragment) if ok else (src.vertex.decode(), src.fragment.decode())
        res_rows = runner(bench_jobs.resolution_scaling, assignment=profile.assignments[0], vertex=vert, fragment=frag,
                          sizes=list(profile.sizes), repeats=profile.repeats)
        for row in res_rows:
            scaling.append({"curve": "resolution_render_readback", "x": row.pixels, "jobs": 1,
                            "seconds": row.render_s + row.readback_s})
            scaling.append({"curve": "resolution_compare", "x": row.pixels, "jobs": 1, "seconds": row.compare_s})
        from ..grading import Sources

        student = Sources(vert.encode(), frag.encode())
        for counted in runner(bench_jobs.scenes_scaling, assignment=profile.assignments[0], sources=student,
                              counts=list(profile.scene_counts), repeats=profile.repeats):
            scaling.append({"curve": "scenes", "x": counted.scenes, "jobs": 1, "seconds": counted.seconds})
        skips = run_worker_skips(runner, profile, corpus, log)
        textures = run_texture_cost(runner, profile, log)
    finally:
        runner.close()
    scaling += run_jobs_curve(profile, corpus, work, log)
    skips += run_cache_savings(profile.course, work, log)
    from .watch import WatchBenchError, save_to_file_latency

    log("grader watch: save -> rewritten --json FILE")
    try:
        watch = save_to_file_latency(work / "watch", profile.course, profile.assignments[0],
                                     saves=WATCH_SAVES[profile.name],
                                     log=log)
    except WatchBenchError as exc:
        raise BenchError(str(exc)) from None
    from .watch import save_to_page_latency

    log("grader watch --report: save -> the served page showing it, in headless Chromium")
    try:
        watch["page"] = save_to_page_latency(work / "watch-page", profile.course, profile.assignments[0],
                                             saves=WATCH_SAVES[profile.name], log=log)
    except WatchBenchError as exc:
        raise BenchError(str(exc)) from None
    except (RuntimeError, TimeoutError, OSError, ImportError) as exc:  # no Chromium (or not POSIX), or it would not start
        watch["page_skipped"] = str(exc)
        log(f"grader watch --report: not measured ({exc})")
    info["textures"] = textures.to_json() if textures is not None else None
    return renderer, rows, info, ratio, scaling, skips, watch
