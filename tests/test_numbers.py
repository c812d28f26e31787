"""A printed number never contradicts the verdict beside it (grader/numbers.py and its users)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, strategies as st

from grader import compare as cmp
from grader.numbers import beside
from grader.rule import Rule
from grader.course.model import Thresholds


def test_ssim_just_below_its_floor_is_printed_below_it():
    assert beside(0.8997, 0.9, 3) == ("0.8997", "0.9000")
    assert beside(0.5, 0.9, 3) == ("0.500", "0.900")
    assert beside(0.9, 0.9, 3) == ("0.900", "0.900")  # equal stays equal


@given(st.floats(0, 1), st.floats(0.001, 0.999), st.integers(1, 4))
def test_order_survives_formatting(value, limit, digits):
    v, lim = beside(value, limit, digits, 100)
    if abs(value - limit) * 100 > 10 ** -(digits + 6):
        assert (float(v) < float(lim)) == (value < limit) and (float(v) > float(lim)) == (value > limit)


def test_the_reason_for_a_near_miss():
    """SSIM just under a floor that 3 decimals would round it onto: the old "0.900 is below 0.900"."""
    ref = np.full((64, 64, 3), 0.5, np.float32)
    cov = np.zeros((64, 64), bool)
    cov[8:56, 8:56] = True
    wide = Thresholds(tolerance=255, shift_radius=1, max_failing_fraction=1.0, min_ssim=0.0)
    for seed in range(50):  # a render whose SSIM rounds up at 3 decimals
        img = ref.copy()
        img[cov] = np.random.default_rng(seed).normal(0.5, 0.05, (int(cov.sum()), 3))
        img = cmp.quantize(img)
        score = cmp.compare(img, cov, ref, cov, wide).ssim
        if float(f"{score:.3f}") > score:
            break
    floor = float(f"{score:.3f}")
    assert floor > score
    th = Thresholds(tolerance=255, shift_radius=1, max_failing_fraction=1.0, min_ssim=floor)
    verdict, reasons = Rule.of_thresholds(th).judge([cmp.compare(img, cov, ref, cov, th)])
    assert verdict.value == "fail" and [r.kind for r in reasons] == ["ssim"]
    said, limit = reasons[0].text.removeprefix("SSIM ").split(" is below ")
    assert float(said) < float(limit), reasons[0].text


@pytest.mark.parametrize("fraction", [0.01004, 0.0104, 0.0125])
def test_fraction_just_over_the_limit(fraction):
    shown, limit = beside(fraction, 0.01, 1, 100)
    assert float(shown) > float(limit), (shown, limit)
