"""The pass rule: the one place that decides pass, partial credit or fail from a comparison's numbers.

:mod:`grader.compare` measures (SSIM over the object region, the tolerance gate's failing
fraction); a :class:`Rule`, made from a scene's YAML (``thresholds``, ``partial_credit``, an
animation's ``frames_to_pass``), judges. Grading (a scene, an animation's frames, the choice of an
accepted variant), robustness, the bench, calibrate, design, stress and ``grader reference verify``
all ask it; the sentences of its reasons are :class:`grader.result.Reason`'s.

The rule (docs/accuracy.md):

- one render passes when none of its pixels is NaN or Inf, its failing fraction is at most
  ``max_failing_fraction`` and its SSIM at least ``min_ssim`` (both limits inclusive);
- a scene passes when its render does; an animation of n frames when at least
  ceil(``frames_to_pass`` × n) of them do;
- a scene that does not pass earns ``partial_credit.fraction`` of its points when it has no
  NaN or Inf pixel, its worst failing fraction is at most ``partial_credit.max_failing_fraction``
  and its worst SSIM at least ``min_ssim``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple, Protocol

from .result import Reason, Verdict

if TYPE_CHECKING:
    from .course.model import PartialCredit, Scene, Thresholds


class Metrics(Protocol):
    """What the rule reads of one comparison (:class:`grader.compare.Comparison` has it)."""

    @property
    def ssim(self) -> float: ...

    @property
    def failing_fraction(self) -> float: ...


class Scores(NamedTuple):
    """The two numbers of a comparison made another way (the bench's scikit-image configurations)."""

    ssim: float
    failing_fraction: float


@dataclass(frozen=True)
class Rule:
    """A scene's pass rule.

    Parameters
    ----------
    max_failing_fraction : float
        The largest share of the compared region's pixels that may fail the tolerance gate.
    min_ssim : float
        The SSIM floor.
    partial : PartialCredit or None
        Partial credit for a scene that fails, if the scene gives any.
    frames_to_pass : float or None
        An animation's share of frames that must pass; None for a scene drawn once.
    """

    max_failing_fraction: float
    min_ssim: float
    partial: PartialCredit | None = None
    frames_to_pass: float | None = None

    @classmethod
    def of(cls, scene: Scene) -> Rule:
        """The rule of ``scene`` as its YAML gives it (an animation's with its ``frames_to_pass``)."""
        return cls.of_thresholds(scene.thresholds, scene.partial, scene.frames_to_pass if scene.frames else None)

    @classmethod
    def of_thresholds(cls, thresholds: Thresholds, partial: PartialCredit | None = None,
                      frames_to_pass: float | None = None) -> Rule:
        """The rule of one render under ``thresholds`` (with partial credit and a frames rule if given)."""
        return cls(thresholds.max_failing_fraction, thresholds.min_ssim, partial, frames_to_pass)

    def within_gate(self, failing_fraction: float) -> bool:
        """Whether a failing fraction is within the limit (inclusive): one of :meth:`passes`' conditions."""
        return failing_fraction <= self.max_failing_fraction

    def above_floor(self, ssim: float) -> bool:
        """Whether an SSIM meets the floor (inclusive): one of :meth:`passes`' conditions."""
        return ssim >= self.min_ssim

    def passes(self, metrics: Metrics, nonfinite_pixels: int = 0) -> bool:
        """Whether one render passes: no NaN/Inf pixel, the failing fraction and SSIM within their limits.

        Parameters
        ----------
        metrics : Metrics
            The render's comparison with its reference (``ssim``, ``failing_fraction``).
        nonfinite_pixels : int
            How many of the render's covered pixels are NaN or Inf.
        """
        return bool(nonfinite_pixels == 0 and self.within_gate(metrics.failing_fraction)
                    and self.above_floor(metrics.ssim))

    def frames_needed(self, frames: int) -> int:
        """How many of an animation's ``frames`` must pass: ceil(frames_to_pass × frames).

        The 1e-9 keeps a product that rounding put just above a whole number on it (0.28 × 25 is
        7.000000000000001 in binary, and 7 frames of 25 must be enough).
        """
        share = 1.0 if self.frames_to_pass is None else self.frames_to_pass
        return math.ceil(share * frames - 1e-9)

    def judge(self, metrics: Sequence[Metrics], nonfinite_pixels: Sequence[int] = ()) -> tuple[Verdict, list[Reason]]:
        """The verdict of a scene from its renders' comparisons, and the reasons a person reads.

        Parameters
        ----------
        metrics : sequence of Metrics
            One comparison per render: a still scene's one, or each frame of an animation.
        nonfinite_pixels : sequence of int, optional
            Each render's NaN/Inf pixel count (none when omitted).

        Returns
        -------
        verdict : Verdict
            ``PASS``, ``PARTIAL`` (failed, with partial credit worth points) or ``FAIL``.
        reasons : list of Reason
            ``match`` when it passes; otherwise ``frames`` (an animation), ``nonfinite``, ``gate`` and
            ``ssim`` where they fail, then ``partial`` where partial credit is earned. The numbers are
            the worst over the renders: the lowest SSIM, the largest failing fraction, all NaN/Inf pixels.
        """
        n = len(metrics)
        nonfinite = list(nonfinite_pixels) or [0] * n
        if n == 0 or len(nonfinite) != n:
            raise ValueError(f"judge needs one NaN/Inf count per comparison ({n} comparisons, {len(nonfinite)} counts)")
        if self.frames_to_pass is None and n != 1:
            raise ValueError(f"a scene drawn once has one comparison, not {n} (an animation's rule has frames_to_pass)")
        worst_ssim = min(m.ssim for m in metrics)
        worst_fraction = max(m.failing_fraction for m in metrics)
        bad = sum(nonfinite)
        failing = [k for k, (m, b) in enumerate(zip(metrics, nonfinite)) if not self.passes(m, b)]
        if n - len(failing) >= self.frames_needed(n):
            return Verdict.PASS, [Reason.match(worst_ssim, worst_fraction)]
        reasons = []
        if self.frames_to_pass is not None:
            reasons.append(Reason.frames(failing, n, None if self.frames_to_pass >= 1 else self.frames_needed(n)))
        if bad:
            reasons.append(Reason.nonfinite(bad))
        if not self.within_gate(worst_fraction):
            reasons.append(Reason.gate(worst_fraction, self.max_failing_fraction))
        if not self.above_floor(worst_ssim):
            reasons.append(Reason.ssim(worst_ssim, self.min_ssim))
        p = self.partial
        if p is not None and bad == 0 and worst_fraction <= p.max_failing_fraction and self.above_floor(worst_ssim):
            reasons.append(Reason.partial(p.fraction))
            return (Verdict.PARTIAL if p.fraction > 0 else Verdict.FAIL), reasons
        return Verdict.FAIL, reasons

    def points(self, verdict: Verdict, max_points: float) -> float:
        """The points a verdict of :meth:`judge` earns out of ``max_points``."""
        if verdict is Verdict.PASS:
            return float(max_points)
        if verdict is Verdict.PARTIAL and self.partial is not None:
            return round(max_points * self.partial.fraction, 6)
        return 0.0
