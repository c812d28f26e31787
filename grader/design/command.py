"""The design verb's work: draw candidates, evaluate them small in a worker, pick a cover, confirm, write YAML."""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from pathlib import Path

import numpy as np

from ..errors import job_failure_line
from ..atomic import write_text
from ..calibrate.coverage import measure as measure_coverage
from ..calibrate.jobs import score_cases
from ..calibrate.scores import CaseScores
from ..calibrate.margins import analyse
from ..corpus import CorpusError, load_corpus
from ..coverage import (LABELS, NAMES, SHOWN_SHARE, light_kinds, not_applicable, not_measured, scene_shares,
                        shown)
from ..grading import Sources
from ..lighting import model as lighting_model
from ..result import Status
from ..robustness import MARGIN_SHARE, SSIM_MARGIN
from ..sandbox import Worker
from ..course.parse import parse_assignment
from ..course.design import design_of
from ..course.yamlcheck import SceneError, load_yaml
from .candidates import candidate, mutate
from .jobs import CandidateNumbers, CaseNumbers, evaluate
from .ranges import _plain, derive
from .select import select
from .writer import assignment_text, scene_block

BATCH = 20  # candidates per worker job: a crash or a timeout costs at most one batch's unfinished part
MIN_FRAME_SHARE = 0.10  # a candidate whose object covers less of its frame is dropped (the shipped: 28–56 %)
CONFIRM_ROUNDS = 4
# every fourth candidate is lit from behind: drawn uniformly, a light lands behind the object as seen
# (n·h < -0.9 on 2 % of the pixels) in 1 candidate of 60 (blinn_phong), too rarely to cover that configuration
BACK_LIT_EVERY = 4
RANDOM_SHARE = 0.6  # of the budget: drawn from the ranges; the rest refines the bottleneck's best candidates
RUNNERS_UP = 2  # per weakest mistake, candidates confirmed beside the chosen ones
WEAKEST = 3  # ... for this many of the weakest mistakes


def _say(text: str, out) -> None:
    print(text, file=out, flush=True)


def _pct(x) -> str:
    return "-" if x is None else f"{100 * x:.2f} %"


class _Design:
    """One run's state: the assignment, its corpus, the candidates and what was measured of them."""

    low: dict[str, CandidateNumbers]  # candidate -> what it measured at the search's resolution
    full: dict[str, CandidateNumbers]  # ... and at its own (confirmed by calibrate's grading)

    def __init__(self, args, out):
        self.args, self.out = args, out
        self.name = args.assignment
        self.course = args.course
        self.path = self.course.file(self.name)
        self.assignment = self.course.load(self.name)
        raw = load_yaml(self.path)
        self.doc = _plain(raw)
        explicit = design_of(self.path, raw)
        corpus_dir = Path(args.corpus) if args.corpus else self.course.corpus_dir
        self.cases = load_corpus(self.name, corpus_dir, self.assignment.files)
        self.mistakes = [c.name for c in self.cases if not c.correct]
        self.correct = [c.name for c in self.cases if c.correct]
        self.jobs = [(c.name, Sources(c.vertex, c.fragment, *self.assignment.files)) for c in self.cases]
        self.model = lighting_model(self.assignment.lighting_model)
        self._positions = {}
        self.ranges = derive(self.assignment, self.doc, self.positions_of, light_kinds(self.assignment, self.model),
                             explicit)
        taken = {s.name for s in self.assignment.scenes}
        self.prefix = next(p for p in ("designed", "design", "proposed") + tuple(f"designed{i}" for i in range(2, 99))
                           if not any(n.startswith(p + "_") for n in taken))
        self.rng = np.random.default_rng(args.seed)
        self._drawn, self._refused = 0, ""
        self.candidates, self.blocks, self.scenes = {}, {}, {}
        self.shows = {}  # candidate -> the coverage configurations it shows (grader/coverage.py)
        skip = {**not_applicable(self.assignment, self.model), **not_measured(self.model)}
        self.applicable = [n for n in NAMES if n not in skip]
        self.low, self.full = {}, {}  # see low and full above

    def mesh_of(self, spec):
        key = spec.key()
        if key not in self._positions:
            self._positions[key] = spec.build()
        return self._positions[key]

    def positions_of(self, spec):
        return self.mesh_of(spec).positions

    def text(self, names, own: bool = False) -> str:
        """The assignment with the named candidates as its scenes (after its own, with ``own``)."""
        blocks = [scene_block(raw) for raw in self.doc["scenes"]] if own else []
        return assignment_text(self.doc, blocks + [self.blocks[n] for n in names])

    # ---------------------------------------------------------------- candidates

    def _add(self, make) -> str | None:
        """A new candidate from ``make(name)``, kept when the parser accepts it (else None)."""
        name = f"{self.prefix}_c{self._drawn:04d}"
        self._drawn += 1
        scene = make(name)
        block = scene_block(scene)
        try:
            parsed = parse_assignment(self.path, assignment_text(self.doc, [block])).scenes[0]
        except SceneError as exc:
            self._refused = str(exc)
            return None
        self.candidates[name], self.blocks[name], self.scenes[name] = scene, block, parsed
        return name

    def draw(self, count: int) -> list:
        """``count`` new candidates drawn from the ranges (a quarter of them back-lit)."""
        directions = self.assignment.light_directions  # the model's and the design: key's
        names: list[str] = []
        tries = 0
        while len(names) < count:
            tries += 1
            if tries > 3 * count + 10:
                raise SceneError(f"grader design could not draw a valid scene from the ranges: {self._refused}")
            back_lit = len(self.candidates) % BACK_LIT_EVERY == BACK_LIT_EVERY - 1
            name = self._add(lambda n: candidate(self.ranges, self.rng, n, self.positions_of, directions,
                                                 back_lit=back_lit))
            if name:
                names.append(name)
        return names

    def refine(self, count: int) -> list:
        """``count`` mutations of the candidates that catch the weakest mistakes best (their bottleneck):
        per each of the WEAKEST mistakes with the lowest best failing fraction, its RUNNERS_UP best candidates."""
        table = self.table()
        eligible = [n for n in self.candidates if self.eligible(n)]
        best = {}
        for m in self.mistakes:
            ranked = sorted((n for n in eligible if m in table[n] and table[n][m][1]), key=lambda n: -table[n][m][0])
            if ranked:
                best[m] = ranked[:RUNNERS_UP]
        weakest = sorted(best, key=lambda m: table[best[m][0]][m][0])[:WEAKEST]
        parents = list(dict.fromkeys(n for m in weakest for n in best[m]))
        if not parents:
            return self.draw(count)
        directions = self.assignment.light_directions  # the model's and the design: key's
        names: list[str] = []
        tries = 0
        while len(names) < count and tries < 3 * count + 10:
            parent = parents[tries % len(parents)]
            tries += 1
            name = self._add(lambda n: mutate(self.ranges, self.rng, self.candidates[parent], self.scenes[parent], n,
                                              self.positions_of, directions))
            if name:
                names.append(name)
        return names

    def search(self, worker, budget: int) -> None:
        """RANDOM_SHARE of the budget drawn from the ranges, the rest in batches of mutations of the bottleneck."""
        first = min(budget, max(BATCH, math.ceil(RANDOM_SHARE * budget)))
        t0 = time.monotonic()
        self.evaluate(worker, self.draw(first), t0, budget)
        while len(self.candidates) < budget:
            batch = self.refine(min(BATCH, budget - len(self.candidates)))
            if not batch:
                break
            self.evaluate(worker, batch, t0, budget)

    # ---------------------------------------------------------------- measuring

    def evaluate(self, worker, names, t0, budget) -> None:
        for start in range(0, len(names), BATCH):
            batch = names[start:start + BATCH]
            result = worker.call(evaluate, timeout=60 + 10 * len(batch) * len(self.jobs) / 10,
                                 course=self.course, assignment=self.name, assignment_text=self.text(batch),
                                 cases=self.jobs, resolution=list(self.ranges.search_resolution))
            if result.status in ("error", "unavailable") and not result.events:
                # the solution does not build, no OpenGL, a parse the parent accepted: nothing will run
                raise RuntimeError(f"evaluating the candidates failed: {result.detail.splitlines()[0]}")
            got = result.value if result.status == "ok" else {k: v for e in result.events for k, v in e.items()}
            if result.status != "ok":
                _say(f"grader design: a batch stopped ({result.status} at {result.stage}: "
                     f"{result.detail.splitlines()[0] if result.detail else ''}); its {len(batch) - len(got)} "
                     f"unfinished candidates are skipped", self.out)
            self.low.update(got)
            for n in got:  # the geometry in this process while the worker renders the next batch's
                sc = self.scenes[n]
                shares = scene_shares(sc, self.mesh_of(sc.mesh), got[n].clipped, self.model)["shares"]
                self.shows[n] = shown(shares, SHOWN_SHARE * sc.thresholds.max_failing_fraction)
            _say(f"  evaluated {len(self.low)}/{budget} candidates ({time.monotonic() - t0:.0f} s)", self.out)

    def confirm(self, worker, names) -> dict:
        """Each named candidate graded at its own resolution by calibrate's job: {candidate: per-case numbers}."""
        result = worker.call(score_cases, timeout=600, course=self.course,
                             assignment=self.name, cases=self.jobs, assignment_text=self.text(names))
        if result.status != "ok" or result.value is None:
            raise RuntimeError(job_failure_line(result, f"confirming {', '.join(names)}").removeprefix("grader: "))
        cases = result.value.cases
        out = {}
        for n in names:
            out[n] = CandidateNumbers([], {c: CaseNumbers(s.failing_fraction, s.ssim, s.passed, s.nonfinite_pixels)
                                           for c, r in cases.items()
                                           if Status(r.status).rendered and (s := r.scenes.get(n)) is not None})
        return out

    def numbers(self, name) -> CandidateNumbers | None:
        return self.full.get(name) or self.low.get(name)

    def eligible(self, name) -> bool:
        """The candidate's reference is usable, its object fills enough of the frame, and every correct
        variant passes it with the robustness margin (half the failing allowance, 0.02 above the SSIM floor)."""
        entry = self.numbers(name)
        low = self.low.get(name)
        coverage = low.coverage if low is not None and low.coverage is not None else 1.0
        if entry is None or entry.problems or coverage < MIN_FRAME_SHARE:
            return False
        t = self.scene_thresholds
        for c in self.correct:
            r = entry.cases.get(c)
            if r is None or not r.passed or r.nonfinite \
                    or (r.failing_fraction or 0.0) > MARGIN_SHARE * t.max_failing_fraction \
                    or (r.ssim is not None and r.ssim < t.min_ssim + SSIM_MARGIN):
                return False
        return True

    @property
    def scene_thresholds(self):
        return self.ranges.templates[0][2].thresholds

    def table(self) -> dict:
        return {n: {m: (e.cases[m].failing_fraction or 0.0, not e.cases[m].passed)
                    for m in self.mistakes if m in e.cases}
                for n in self.candidates if (e := self.numbers(n)) is not None}

    def choose(self, worker):
        """The greedy cover on the small renders, then confirmed: the chosen candidates (and the runners-up of
        the weakest mistakes) graded at their own resolution replace their small numbers, until the cover
        is made of confirmed candidates only."""
        selection = None
        for round_ in range(CONFIRM_ROUNDS):
            table = self.table()
            eligible = [n for n in self.candidates if self.eligible(n)]
            selection = select(table, eligible, self.mistakes)
            todo = [n for n in selection.chosen if n not in self.full]
            if not todo:
                return selection
            weakest = sorted(selection.strongest.items(), key=lambda kv: kv[1][1])[:WEAKEST]
            for m, _ in weakest:
                ranked = sorted((n for n in eligible if m in table[n] and table[n][m][1] and n not in self.full),
                                key=lambda n: -table[n][m][0])
                todo += [n for n in ranked[:RUNNERS_UP] if n not in todo]
            _say(f"  confirming {len(todo)} candidates at their own resolution (round {round_ + 1})", self.out)
            self.full.update(self.confirm(worker, todo))
        table = self.table()
        return select(table, [n for n in self.candidates if self.eligible(n) and n in self.full], self.mistakes)

    def cover(self, worker, chosen) -> list:
        """Scenes added for the coverage configurations the chosen ones do not show: greedily the eligible
        candidate showing most of those still open, confirmed at its own resolution before it counts.
        [(candidate, the configurations it was added for)]: the caller names them before it says so."""
        open_ = set(self.applicable) - set().union(*[self.shows.get(n, set()) for n in chosen])
        added: list = []
        refused = set()
        while open_:
            taken = {a for a, _ in added}
            ranked = sorted((n for n in self.candidates if n in self.shows and n not in chosen and n not in taken
                             and n not in refused and self.eligible(n) and self.shows[n] & open_),
                            key=lambda n: (-len(self.shows[n] & open_), list(self.candidates).index(n)))
            if not ranked:
                break
            n = ranked[0]
            if n not in self.full:
                self.full.update(self.confirm(worker, [n]))
            if not self.eligible(n):
                refused.add(n)
                continue
            added.append((n, sorted(self.shows[n] & open_)))
            open_ -= self.shows[n]
        return added


# -------------------------------------------------------------------- the scenes' texts

def _describe(spec, scene_cov: dict) -> str:
    shares, need = scene_cov["shares"], scene_cov["needed_share"]

    def shown(name):
        return shares.get(name) is not None and shares[name] >= need

    light = ("lit by directional and point lights" if shown("directional_light") and shown("point_light") else
             "lit by a point light" if shown("point_light") else
             "lit by a directional light" if shown("directional_light") else
             "with its light behind it" if shown("unlit_side") else "lit by its lights")
    parts = [f"A {spec.describe()}" + (", scaled non-uniformly," if shown("non_uniform_scale") else ""), light]
    extra = [w for c, w in (("light_behind", "from behind"), ("close_light", "close to the surface")) if shown(c)]
    if extra:
        parts[-1] += " " + " and ".join(extra)
    text = " ".join(parts)
    if shown("grazing_view"):
        text += ", partly seen at grazing angles"
    return text + " (a scene proposed by grader design: say here what it tests)."


def run(args) -> int:
    out = sys.stderr if not args.out else sys.stdout
    t_start = time.monotonic()
    try:
        d = _Design(args, out)
    except (SceneError, CorpusError, ValueError) as exc:
        print(f"grader: {exc}", file=sys.stderr)
        return 2
    if not d.mistakes:
        print(f"grader: the corpus of {d.name} has no mistakes (expect: fail): nothing to design scenes for",
              file=sys.stderr)
        return 2
    w, h = d.ranges.search_resolution
    _say(f"{d.name}: {len(d.mistakes)} mistakes, {len(d.correct)} correct variants; {args.budget} candidates "
         f"searched at {w}x{h}", out)
    for line in d.ranges.describe():
        _say(f"  range: {line}", out)
    with Worker() as worker:
        try:
            d.search(worker, args.budget)
            selection = d.choose(worker)
            if not selection.chosen:
                print(f"grader: no candidate of {args.budget} catches a mistake of {d.name} while every correct "
                      f"variant passes it: widen the ranges (the design: key, docs/assignments.md) or raise --budget",
                      file=sys.stderr)
                return 1
            added = d.cover(worker, list(selection.chosen))
            chosen = list(selection.chosen) + [n for n, _ in added]
            final = [f"{d.prefix}_{i + 1}" for i in range(len(chosen))]  # the names written: the only ones printed
            for new, old in zip(final, chosen):
                d.candidates[new] = dict(d.candidates[old], name=new)
                d.blocks[new] = scene_block(d.candidates[new])
            for new, (_, configurations) in zip(final[len(selection.chosen):], added):
                _say(f"  added scene {new} for the coverage: {'; '.join(LABELS[c] for c in configurations)}", out)
            # the coverage first: it gives the scenes' texts, and a text is part of what calibrate checks
            designed_only = parse_assignment(d.path, d.text(final))
            coverage = measure_coverage(worker, d.course, designed_only, d.text(final))
            for new, scene in zip(final, designed_only.scenes):
                rest = {k: v for k, v in d.candidates[new].items() if k not in ("name", "tests")}
                d.candidates[new] = {"name": new, "tests": _describe(scene.mesh, coverage["scenes"][new]), **rest}
                d.blocks[new] = scene_block(d.candidates[new])
            # the final numbers: the designed scenes and the assignment's own, graded as calibrate grades them
            both = d.text(final, own=True)
            result = worker.call(score_cases, timeout=900, course=d.course,
                                 assignment=d.name, cases=d.jobs, assignment_text=both)
            if result.status != "ok":
                raise RuntimeError(job_failure_line(result, "grading the designed scenes").removeprefix("grader: "))
        except (RuntimeError, SceneError) as exc:
            print(f"grader: {exc}", file=sys.stderr)
            return 2
    everything = parse_assignment(d.path, both)
    designed = dataclasses.replace(everything, scenes=tuple(s for s in everything.scenes if s.name in final))
    own = dataclasses.replace(everything, scenes=tuple(s for s in everything.scenes if s.name not in final))
    assert result.value is not None  # status ok
    per_case = result.value.cases
    report, before = _analyse(designed, d.cases, per_case), _analyse(own, d.cases, per_case)
    seconds = time.monotonic() - t_start
    text = _yaml(d, designed, per_case, report, before, coverage, selection, seconds)
    if args.out:
        write_text(Path(args.out), text)
    else:
        sys.stdout.write(text)
    _say(f"\n{d.name}: {len(final)} scenes designed ({', '.join(final)}), {seconds:.0f} s", out)
    _say(f"  margin, the designed scenes:        {_margin_line(report)}", out)
    _say(f"  margin, the assignment's own scenes: {_margin_line(before)}", out)
    holes = coverage["holes"]
    _say(f"  coverage of the designed scenes: {'holes: ' + '; '.join(LABELS[h] for h in holes) if holes else 'no hole'}",
         out)
    if args.out:
        _say(f"  written to {args.out}: paste its scenes under scenes: in assignments/{d.name}.yaml", out)
    return 0 if report["ok"] else 1


def _analyse(assignment, cases, per_case: dict[str, CaseScores]) -> dict:
    """calibrate's analysis of the scenes of ``assignment`` alone (the results hold both sets)."""
    names = {s.name for s in assignment.scenes}
    subset = {c: dataclasses.replace(r, scenes={n: v for n, v in r.scenes.items() if n in names})
              for c, r in per_case.items()}
    return analyse(assignment, cases, subset)


def _margin_line(r: dict) -> str:
    ff = r["margin"]["failing_fraction"]
    if ff["weakest_mistake"] is None:
        return "no mistake graded"
    return (f"weakest mistake {_pct(ff['weakest_mistake'])} at its strongest scene ({ff['weakest_mistake_case']} in "
            f"{ff['weakest_mistake_scene']}), worst correct variant {_pct(ff['worst_correct'])}, limit "
            f"{_pct(ff['threshold'])}" + (f"; UNCAUGHT: {', '.join(r['uncaught'])}" if r["uncaught"] else ""))


def _yaml(d, designed, per_case, report, before, coverage, selection, seconds) -> str:
    """The file: a header of comments (how it was found, the margins, per mistake its strongest scene),
    then ``scenes:`` and each scene with what it catches as comments."""
    w, h = d.ranges.search_resolution
    head = [f"grader design --assignment {d.name} --budget {d.args.budget} --seed {d.args.seed}: "
            f"{len(designed.scenes)} scenes to paste under scenes: in assignments/{d.name}.yaml",
            f"{d.args.budget} candidates searched at {w}x{h}; the chosen ones confirmed at their own resolution with "
            f"every case of the corpus ({len(d.mistakes)} mistakes, {len(d.correct)} correct variants); {seconds:.0f} s",
            "ranges: " + "; ".join(d.ranges.describe()),
            f"margin of these scenes: {_margin_line(report)}",
            f"margin of the assignment's own scenes: {_margin_line(before)}"]
    if selection.uncatchable:
        head.append(f"no candidate catches {', '.join(selection.uncatchable)}: widen the ranges or raise --budget")
    head.append(f"per mistake, its strongest scene here (failing fraction, limit "
                f"{_pct(d.scene_thresholds.max_failing_fraction)}):")
    for m in sorted(report["mistakes"], key=lambda m: m["failing_fraction"] or 0.0):
        head.append(f"  {m['name']}: {_pct(m['failing_fraction'])} in {m['strongest_scene']}"
                    + ("" if m["caught_by"] else " (UNCAUGHT)"))
    head.append("Check each tests: text (students read it), then run grader reference build and grader calibrate "
                "with the scenes pasted; mark one hidden: true if the course keeps a hidden scene.")
    by_scene = {s["name"]: s for s in report["scenes"]}
    blocks = []
    for scene in designed.scenes:
        s = by_scene[scene.name]
        caught = sorted(((m, per_case[m].scenes[scene.name].failing_fraction) for m in s["caught"]),
                        key=lambda x: -(x[1] or 0.0))
        cw = s["correct_worst"]
        cov = coverage["scenes"][scene.name]
        shows = [LABELS[c] for c, v in cov["shares"].items() if v is not None and v >= cov["needed_share"]]
        rw, rh = scene.resolution
        comments = [f"catches {len(caught)} of {len(d.mistakes)} mistakes (failing fraction at {rw}x{rh}, limit "
                    f"{_pct(s['thresholds']['max_failing_fraction'])}): "
                    + ", ".join(f"{m} {_pct(ff)}" for m, ff in caught),
                    (f"correct variants: worst {_pct(cw['failing_fraction'][0])} failing, SSIM {cw['ssim'][0]:.4f}"
                     if cw["ssim"][0] is not None else "no correct variant graded"),
                    "shows: " + (", ".join(shows) or "none of calibrate's coverage configurations")]
        blocks.append(scene_block(d.candidates[scene.name], comments))
    return "".join(f"# {line}\n" for line in head) + "scenes:\n" + "\n".join(blocks)
