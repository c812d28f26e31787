"""The pass rule (grader/rule.py) at its boundaries, and that grading, compare and the rest go through it.

Every limit is inclusive: a failing fraction exactly at the limit passes and the next float above
fails; SSIM exactly at the floor passes and the next float below fails. One NaN/Inf pixel fails
a render and rules out partial credit. Partial credit is earned only within its own limit, with
SSIM above the floor. An animation of n frames passes when at least ceil(frames_to_pass × n) do.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import COURSE
from grader import compare as cmp
from grader.grading import score_scene
from grader.result import Verdict
from grader.rule import Rule, Scores
from grader.course.model import PartialCredit, Thresholds

LIMIT, FLOOR = 0.01, 0.9
RULE = Rule(LIMIT, FLOOR)
PARTIAL = Rule(LIMIT, FLOOR, PartialCredit(0.04, 0.5))
above, below = (lambda x: np.nextafter(x, 2.0)), (lambda x: np.nextafter(x, -2.0))


def test_a_failing_fraction_exactly_at_the_limit_passes_and_just_above_fails():
    assert RULE.passes(Scores(1.0, LIMIT)) and RULE.within_gate(LIMIT)  # the report's tick is the same test
    assert not RULE.passes(Scores(1.0, above(LIMIT))) and not RULE.within_gate(above(LIMIT))
    verdict, reasons = RULE.judge([Scores(1.0, above(LIMIT))])
    assert verdict is Verdict.FAIL and [r.kind for r in reasons] == ["gate"]
    assert (reasons[0].value, reasons[0].limit) == (above(LIMIT), LIMIT)


def test_ssim_exactly_at_the_floor_passes_and_just_below_fails():
    assert RULE.passes(Scores(FLOOR, 0.0)) and RULE.above_floor(FLOOR)
    assert not RULE.passes(Scores(below(FLOOR), 0.0)) and not RULE.above_floor(below(FLOOR))
    verdict, reasons = RULE.judge([Scores(below(FLOOR), 0.0)])
    assert verdict is Verdict.FAIL and [r.kind for r in reasons] == ["ssim"]
    assert "is below" in reasons[0].text


def test_one_nonfinite_pixel_fails_and_earns_no_partial_credit():
    perfect = Scores(1.0, 0.0)
    assert PARTIAL.passes(perfect) and not PARTIAL.passes(perfect, nonfinite_pixels=1)
    verdict, reasons = PARTIAL.judge([perfect], [1])
    assert verdict is Verdict.FAIL and [r.kind for r in reasons] == ["nonfinite"]
    assert PARTIAL.points(verdict, 2.0) == 0.0
    assert reasons[0].text.startswith("1 pixel of the render are NaN or Inf")


def test_partial_credit_only_within_its_limit_and_above_the_floor():
    at = PARTIAL.judge([Scores(1.0, 0.04)])
    assert at[0] is Verdict.PARTIAL and [r.kind for r in at[1]] == ["gate", "partial"]
    assert PARTIAL.points(at[0], 3.0) == 1.5
    assert at[1][1].text == "close: 50% of the points"
    over = PARTIAL.judge([Scores(1.0, above(0.04))])
    assert over[0] is Verdict.FAIL and [r.kind for r in over[1]] == ["gate"]
    low = PARTIAL.judge([Scores(below(FLOOR), 0.02)])  # within the partial limit, but SSIM under the floor
    assert low[0] is Verdict.FAIL and [r.kind for r in low[1]] == ["gate", "ssim"]
    assert RULE.judge([Scores(1.0, 0.02)])[0] is Verdict.FAIL  # no partial credit given: none earned


def test_a_pass_reads_the_worst_numbers():
    rule = Rule(LIMIT, FLOOR, frames_to_pass=1.0)
    verdict, reasons = rule.judge([Scores(0.99, 0.002), Scores(0.95, 0.0)])
    assert verdict is Verdict.PASS and [r.kind for r in reasons] == ["match"]
    assert reasons[0].value == 0.002 and "SSIM 0.9500" in reasons[0].text
    assert rule.points(verdict, 2) == 2.0


@pytest.mark.parametrize("share, frames, needed", [(1.0, 8, 8), (0.875, 16, 14), (0.7, 10, 7), (0.5, 3, 2),
                                                   (0.99, 10, 10), (0.1, 4, 1),
                                                   (0.28, 25, 7)])  # 0.28 × 25 is 7.000000000000001
def test_an_animation_needs_ceil_of_its_share_of_frames(share, frames, needed):
    rule = Rule(LIMIT, FLOOR, frames_to_pass=share)
    assert rule.frames_needed(frames) == needed == math.ceil(round(share * frames, 9))
    good, bad = Scores(1.0, 0.0), Scores(1.0, 0.5)
    enough = [good] * needed + [bad] * (frames - needed)
    assert rule.judge(enough)[0] is Verdict.PASS
    if needed:
        short = [good] * (needed - 1) + [bad] * (frames - needed + 1)
        verdict, reasons = rule.judge(short)
        assert verdict is Verdict.FAIL and reasons[0].kind == "frames"
        assert (reasons[0].value, reasons[0].limit) == (frames - needed + 1, frames)
        need = "all" if share >= 1 else f"at least {needed}"
        assert reasons[0].text.endswith(f"of {frames} fail ({need} must pass)")


def test_a_frame_with_nonfinite_pixels_fails_that_frame():
    rule = Rule(LIMIT, FLOOR, PartialCredit(0.04, 0.5), frames_to_pass=0.5)
    good = Scores(1.0, 0.0)
    assert rule.judge([good] * 4, [0, 0, 3, 5])[0] is Verdict.PASS  # 2 of 4 pass
    verdict, reasons = rule.judge([good] * 4, [0, 2, 3, 5])
    assert verdict is Verdict.FAIL and [r.kind for r in reasons] == ["frames", "nonfinite"]
    assert reasons[0].text == "frames 1, 2, 3 of 4 fail (at least 2 must pass)" and reasons[1].value == 10


def test_a_still_rule_judges_one_render():
    with pytest.raises(ValueError):
        RULE.judge([Scores(1.0, 0.0)] * 2)
    with pytest.raises(ValueError):
        RULE.judge([Scores(1.0, 0.0)], [0, 0])


def test_the_rule_of_a_scene_is_its_yaml():
    a = COURSE.load("moving_light")
    for scene in a.scenes:
        rule = Rule.of(scene)
        t = scene.thresholds
        assert (rule.max_failing_fraction, rule.min_ssim, rule.partial) == (t.max_failing_fraction, t.min_ssim,
                                                                            scene.partial)
        assert rule.frames_to_pass == scene.frames_to_pass and scene.frames
        assert Rule.of(scene.renders[0]).frames_to_pass is None  # one frame is one render
    assert {Rule.of(s).frames_needed(len(s.frames)) for s in a.scenes} >= {14, 8}


def test_grading_scores_a_scene_by_the_rule():
    """score_scene's verdict, points and reasons are the rule's, frame by frame."""
    a = COURSE.load("moving_light")
    scene = next(s for s in a.scenes if s.frames_to_pass < 1)
    rule = Rule.of(scene)
    n, need = len(scene.frames), rule.frames_needed(len(scene.frames))
    cases = {"pass": [Scores(0.99, 0.0)] * need + [Scores(0.95, 0.03)] * (n - need),
             "partial": [Scores(0.99, 0.0)] * (need - 1) + [Scores(0.95, 0.03)] * (n - need + 1),
             "fail": [Scores(0.99, 0.0)] * (need - 1) + [Scores(0.95, 0.2)] * (n - need + 1)}
    for expected, metrics in cases.items():
        scored = score_scene(scene, [(m, 0) for m in metrics])
        verdict, reasons = rule.judge(metrics)
        assert verdict.value == expected
        assert scored.reasons == reasons and scored.points == rule.points(verdict, scene.points)
        assert scored.passed == (verdict is Verdict.PASS)
        assert [f.passed for f in scored.frames] == [rule.passes(m) for m in metrics]


def test_compare_returns_metrics_only():
    """The comparison measures; it carries no verdict and no sentence the rule could disagree with."""
    image = cmp.quantize(np.full((16, 16, 3), 0.5, np.float32))
    cov = np.ones((16, 16), bool)
    r = cmp.compare(image, cov, image, cov, Thresholds(3, 1, 0.0, 1.0))
    assert not hasattr(r, "passed") and not hasattr(r, "reason")
    assert (r.ssim, r.failing_fraction, r.failing_count, r.region_pixels) == (1.0, 0.0, 0, 256)
    assert Rule.of_thresholds(Thresholds(3, 1, 0.0, 1.0)).passes(r)  # both limits met exactly
