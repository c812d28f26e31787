"""Worker side of ``grader design``: render candidate scenes small with the solution and every corpus case.

Every GL call happens here, through :func:`grader.draw.render_scene` (the path grading uses) and the
comparison grading uses (:func:`grader.compare.compare`, judged by the scene's own :class:`grader.rule.Rule`), on
low-resolution copies of the candidates (:func:`at_resolution`, the bench's resize for any aspect). Programs are
built once per worker and kept across batches. Each candidate's numbers are streamed as they are made
(``progress(data=...)``), so a batch cut short by a crash or a timeout keeps what it finished.
"""

from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .. import compare as cmp
from ..coverage import CLIPPED_ABOVE
from ..calibrate.jobs import assignment_in
from ..draw import render_scene
from ..grading import build_program
from ..jobs import solution_program
from ..refstore import reference_problems
from ..rule import Rule
from ..course.model import variant_names
from ..workerstate import AssignmentKey, DesignPrograms


class CaseNumbers(NamedTuple):
    """One corpus case on one candidate scene, under the scene's rule."""

    failing_fraction: float | None
    ssim: float | None
    passed: bool | None
    nonfinite: int | None


@dataclass
class CandidateNumbers:
    """What a candidate scene measured: by :func:`evaluate` (small), or by calibrate's grading at its own size
    (grader design's confirmation, which leaves ``coverage`` and ``clipped`` out)."""

    problems: list[str]  # why its reference must not be graded against (refstore.reference_problems)
    cases: dict[str, CaseNumbers] = field(default_factory=dict)  # case -> numbers; absent: did not build
    coverage: float | None = None  # the share of the frame the object covers
    clipped: float | None = None  # the share of the covered pixels the solution's unclamped output puts above
    #                               grader.coverage.CLIPPED_ABOVE


def _programs(state, course, assignment, cases: list) -> dict:
    """name -> built Program (or None: it did not build), the solution's under None's key ``""``, each
    accepted variant's under ``variant:NAME``; built once per worker (WorkerState.design_programs)."""
    key = AssignmentKey(course, assignment.name)
    kept = state.design_programs.get(key)
    if kept is None:
        kept = state.design_programs[key] = DesignPrograms(solution_program(state.renderer, course, assignment)[0])
    out = {"": kept.solution}
    for variant in variant_names(assignment):  # each accepted variant's solution: a reference too
        if variant not in kept.variants:
            kept.variants[variant] = solution_program(state.renderer, course, assignment, variant=variant)[0]
        out[f"variant:{variant}"] = kept.variants[variant]
    for name, sources in cases:
        digest = hashlib.sha256((sources.vertex or b"") + b"\0" + (sources.fragment or b"")).hexdigest()
        if digest not in kept.cases:
            program, _ = build_program(state.renderer, assignment, sources)
            kept.cases[digest] = program
        out[name] = kept.cases[digest]
    return out


def at_resolution(scene, resolution):
    """The scene drawn at ``resolution`` (w, h): the same camera, the projection's aspect from the new size."""
    return scene if tuple(scene.resolution) == tuple(resolution) else dataclasses.replace(scene, resolution=tuple(resolution))


def evaluate(state, progress, course, assignment: str, assignment_text: str, cases: list,
             resolution) -> dict[str, CandidateNumbers]:
    """Each scene of ``assignment_text`` at ``resolution``: the solution's render as the reference (and each
    accepted variant's, as grading has them), then every case's failing fraction, SSIM and verdict under the
    scene's rule against the closest of them. Returns scene name -> its :class:`CandidateNumbers` (each also
    streamed as ``progress(data={scene name: numbers})``); a case that does not build is absent from its cases."""
    a = assignment_in(state, course, assignment, assignment_text)
    programs = _programs(state, course, a, cases)
    r = state.renderer
    out = {}
    for scene in a.scenes:
        progress(f"design: rendering candidate {scene.name}")
        sc = at_resolution(scene, resolution)
        frame = render_scene(r, programs[""], sc)
        nonfinite = int((cmp.nonfinite_pixels(frame.color) & frame.coverage).sum())
        covered = int(frame.coverage.sum())
        over = (np.nan_to_num(frame.color, nan=0.0).max(axis=2) > CLIPPED_ABOVE) & frame.coverage
        entry = CandidateNumbers(reference_problems(sc, frame.coverage, nonfinite),
                                 coverage=float(frame.coverage.mean()),
                                 clipped=float(over.sum()) / covered if covered else 0.0)
        refs = [(cmp.quantize(frame.color), frame.coverage)]
        for variant in variant_names(a):  # a case passes when it matches the model's render or a variant's
            vf = render_scene(r, programs[f"variant:{variant}"], sc)
            v_bad = int((cmp.nonfinite_pixels(vf.color) & vf.coverage).sum())
            entry.problems += [f"(accepted variant {variant}) {p}"
                               for p in reference_problems(sc, vf.coverage, v_bad)]
            refs.append((cmp.quantize(vf.color), vf.coverage))
        if not entry.problems:
            rule = Rule.of(sc)
            stats = [cmp.reference_stats(ref, sc.thresholds) for ref, _ in refs]
            for name, _ in cases:
                program = programs[name]
                if program is None:
                    continue
                f = render_scene(r, program, sc)
                bad = int((cmp.nonfinite_pixels(f.color) & f.coverage).sum())
                image = cmp.quantize(f.color)
                res = None
                for (ref, ref_cov), st in zip(refs, stats):
                    this = cmp.compare(image, f.coverage, ref, ref_cov, sc.thresholds, stats=st)
                    if res is None or (rule.passes(this), -this.failing_fraction) > (rule.passes(res),
                                                                                     -res.failing_fraction):
                        res = this
                    if rule.passes(res):
                        break
                assert res is not None  # refs holds the model's render at least
                entry.cases[name] = CaseNumbers(round(res.failing_fraction, 6), round(res.ssim, 6),
                                                rule.passes(res, bad), bad)
        out[scene.name] = entry
        progress(f"design: candidate {scene.name} done", data={scene.name: entry})
    return out


def release(state, progress, course, assignment: str) -> int:
    """Free the programs :func:`evaluate` kept for ``assignment`` of ``course``; how many."""
    kept = state.design_programs.pop(AssignmentKey(course, assignment), None)
    programs = kept.all() if kept is not None else []
    for program in programs:
        state.renderer.release(program)
    return len(programs)
