"""What the bench's worker jobs return (grader/bench/jobs.py): seconds, scores and verdicts, as fields the
parent (grader/bench/command.py) reads into bench.csv, the plot and summary.md. Pure data."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, NamedTuple


class SceneTiming(NamedTuple):
    """One scene of a sweep's configuration: its scores and verdict, and the medians of its phases."""

    ssim: float
    failing_fraction: float
    passed: bool
    draw: float
    readback: float
    compare: float
    truth_ssim: float | None  # the supersampled "truth" render's SSIM (with a truth factor)


class TruthScore(NamedTuple):
    ssim: float
    passed: bool
    factor: int  # the supersampling factor it was rendered at


@dataclass
class Sweep:
    """:func:`sweep_case`'s result: ``build_error`` set (and nothing else) when the case does not build."""

    compile: float = 0.0
    first_draw: float = 0.0  # llvmpipe's JIT at the first draw
    configs: dict[str, dict[str, SceneTiming]] = field(default_factory=dict)  # configuration -> scene -> timing
    truth: dict[str, dict[str, TruthScore]] = field(default_factory=dict)  # resolution (str) -> scene -> score
    build_error: str | None = None


class GradeTiming(NamedTuple):
    """A grading loop timed: its seconds, per phase, and each scene's verdict."""

    seconds: float
    phases: dict[str, float]
    verdicts: dict[str, bool | None]


class CompileErrorTiming(NamedTuple):
    seconds: float
    status: str  # the assignment's grader.result.Status value


class ScenesRow(NamedTuple):
    scenes: int
    seconds: float


class TrianglesRow(NamedTuple):
    triangles: int
    render_s: float
    readback_s: float


class ResolutionRow(NamedTuple):
    pixels: int
    size: int
    render_s: float
    readback_s: float
    compare_s: float


class Saving(NamedTuple):
    """What one in-worker skip saves (a row of skips.csv)."""

    name: str
    with_skip_s: float
    without_s: float
    unit: str


@dataclass
class TextureTiming:
    assignment: str
    scene: str
    resolution: list
    render_s: float
    total_s: float


@dataclass
class TextureCost:
    """:func:`texture_cost`'s result; ``to_json`` is bench.json's ``meta.textures``."""

    textured: TextureTiming
    plain: TextureTiming
    repeats: int
    uploads_timing: int
    distinct_textures: int
    scenes: int
    uploads_first: int
    uploads_second: int
    solution_passed: bool
    texture_uploads_total: int
    ratio_render: float
    ratio_total: float

    def to_json(self) -> dict[str, Any]:
        return dataclasses.asdict(self)
