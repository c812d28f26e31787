"""What calibrate's worker job returns (grader/calibrate/jobs.py ``score_cases``): per corpus case, its status
and per scene the numbers the margins are made of. Pure data: the margins (margins.py), the accepted
variants' section (variants.py), the mistake renders (command.py) and grader design read the fields;
``to_json`` is the case as calibrate's --json document writes it."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np


class SceneScores(NamedTuple):
    ssim: float | None
    failing_fraction: float | None
    passed: bool | None
    nonfinite_pixels: int | None
    variant: str | None = None  # the accepted variant whose reference it matched (None: the model's)

    def to_json(self) -> dict[str, Any]:
        return {"ssim": self.ssim, "failing_fraction": self.failing_fraction, "passed": self.passed,
                "nonfinite_pixels": self.nonfinite_pixels, "variant": self.variant}


@dataclass
class CaseScores:
    status: str  # the assignment's grader.result.Status value
    scenes: dict[str, SceneScores]  # scene name -> its numbers
    errors: list[str] = field(default_factory=list)  # the first three of the result's errors
    images: dict[str, np.ndarray] | None = None  # render label -> RGBA8 render (the cases asked to keep them)

    def to_json(self) -> dict[str, Any]:
        """The case without its images."""
        return {"status": self.status, "errors": self.errors,
                "scenes": {name: s.to_json() for name, s in self.scenes.items()}}


@dataclass
class ScoredCases:
    renderer: str
    stale: list[str]  # reference images the worker rendered afresh (stale or missing)
    cases: dict[str, CaseScores]  # case name -> its scores
