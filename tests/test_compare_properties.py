"""Property tests of grader/compare.py: the grader's own numerics must never be the problem.

Hypothesis draws images, coverages and thresholds; every property is one the verdict
relies on: identical images score 1 and pass (grader/rule.py judges), the gate and SSIM are symmetric, scores
stay in [-1, 1] and are never NaN (constant images, all background, a one-pixel object,
NaN and Inf renders after quantisation, images smaller than the 11 x 11 window), the SSIM
map is scikit-image's, and more noise never scores better.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from grader import compare as cmp
from grader.rule import Rule
from grader.course.model import Thresholds

# local settings, not a global profile: other modules keep their own. Derandomized so the
# suite is reproducible; every property also passed 1,500 random examples (300 for skimage).
examples = settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])

THRESHOLDS = Thresholds(tolerance=3, shift_radius=1, max_failing_fraction=0.01, min_ssim=0.9)

sizes = st.tuples(st.integers(1, 24), st.integers(1, 24))


@st.composite
def image_and_coverage(draw, shape=None):
    h, w = shape or draw(sizes)
    levels = draw(hnp.arrays(np.uint8, (h, w, 3)))
    coverage = draw(hnp.arrays(np.bool_, (h, w)))
    return levels.astype(np.float32) / np.float32(255.0), coverage


@st.composite
def pairs(draw):
    shape = draw(sizes)
    return draw(image_and_coverage(shape)), draw(image_and_coverage(shape))


thresholds = st.builds(Thresholds, tolerance=st.floats(0, 20), shift_radius=st.integers(0, 3),
                       max_failing_fraction=st.floats(0, 1), min_ssim=st.floats(-1, 1))


def _finite_in_range(result: cmp.Comparison):
    assert math.isfinite(result.ssim) and -1.0 <= result.ssim <= 1.0
    assert math.isfinite(result.failing_fraction) and 0.0 <= result.failing_fraction <= 1.0


@examples
@given(image_and_coverage(), thresholds)
def test_identical_images_score_one_and_pass(ic, th):
    image, coverage = ic
    result = cmp.compare(image, coverage, image.copy(), coverage.copy(), th)
    assert result.failing_count == 0
    assert result.ssim == pytest.approx(1.0, abs=1e-5)
    if th.min_ssim <= 0.99999:
        assert Rule.of_thresholds(th).passes(result)


@examples
@given(pairs(), thresholds)
def test_compare_is_symmetric_and_in_range(pair, th):
    (a, ca), (b, cb) = pair
    ab = cmp.compare(a, ca, b, cb, th)
    ba = cmp.compare(b, cb, a, ca, th)
    _finite_in_range(ab)
    assert np.array_equal(ab.failing, ba.failing)
    assert ab.ssim == pytest.approx(ba.ssim, abs=1e-6)
    assert Rule.of_thresholds(th).passes(ab) == Rule.of_thresholds(th).passes(ba)


@examples
@given(pairs(), st.integers(0, 3), st.floats(0, 0.1))
def test_gate_is_symmetric(pair, radius, tolerance):
    (a, _), (b, _) = pair
    assert np.array_equal(cmp.failing_pixels(a, b, shift_radius=radius, tolerance=tolerance),
                          cmp.failing_pixels(b, a, shift_radius=radius, tolerance=tolerance))


@examples
@given(pairs())
def test_ssim_map_is_symmetric_and_bounded(pair):
    (a, _), (b, _) = pair
    s = cmp.ssim_map(a, b, data_range=1.0)
    # to rounding, not bit for bit: BLAS may sum a plane differently by where it sits in a tile
    np.testing.assert_allclose(s, cmp.ssim_map(b, a, data_range=1.0), atol=1e-12, rtol=0)
    assert np.isfinite(s).all()
    # float64 moments: E[x^2] - E[x]^2 still cancels, but to ~1e-16 (float32 moments put a
    # constant 0.8 image at 1.0000101, which hypothesis found); scores are clipped exactly
    assert (s >= -1.0 - 1e-12).all() and (s <= 1.0 + 1e-12).all()


@given(st.tuples(st.integers(11, 32), st.integers(11, 32)).flatmap(lambda s: st.tuples(
    hnp.arrays(np.uint8, (*s, 3)), hnp.arrays(np.uint8, (*s, 3)))))
@settings(max_examples=25, deadline=None, derandomize=True)
def test_ssim_map_equals_scikit_image(pair):
    from skimage.metrics import structural_similarity

    a, b = (x.astype(np.float64) / 255.0 for x in pair)
    _, ref = structural_similarity(a, b, gaussian_weights=True, sigma=1.5, use_sample_covariance=False,
                                   channel_axis=-1, data_range=1.0, full=True)
    ours = cmp.ssim_map(a, b, data_range=1.0)
    np.testing.assert_allclose(ours, ref.mean(axis=2), atol=1e-12, rtol=0)
    # float32 input (what renders are) is computed in float64 too, against scikit-image's float64 map
    ours32 = cmp.ssim_map(a.astype(np.float32), b.astype(np.float32), data_range=1.0)
    _, ref32 = structural_similarity(a.astype(np.float32).astype(np.float64), b.astype(np.float32).astype(np.float64),
                                     gaussian_weights=True, sigma=1.5, use_sample_covariance=False,
                                     channel_axis=-1, data_range=1.0, full=True)
    np.testing.assert_allclose(ours32, ref32.mean(axis=2), atol=1e-12, rtol=0)


@examples
@given(pairs(), st.integers(0, 3), st.floats(0, 20))
def test_integer_gate_equals_float_gate_on_8bit_images(pair, radius, tolerance):
    """compare() gates on 8-bit codes; diagnosis and the oracle call the float gate: one verdict."""
    (a, _), (b, _) = pair
    codes = [np.rint(x * 255).astype(np.uint8) for x in (a, b)]
    assert np.array_equal(cmp.failing_codes(*codes, shift_radius=radius, tolerance=int(tolerance)),
                          cmp.failing_pixels(a, b, shift_radius=radius, tolerance=tolerance / 255.0))


@pytest.mark.parametrize("t", [0, 1, 3, 20])
def test_a_difference_of_exactly_the_tolerance_passes_both_ways(t):
    """Every code k against k + t passes and k + t + 1 fails, in both directions and both gates
    (in float32, k/255 - 3/255 lies below (k-3)/255 for 16 values of k: the float gate once
    failed some of them one way only)."""
    k = np.arange(0, 256 - t - 1, dtype=np.uint8)
    lo, at, over = (np.stack([v] * 3, axis=-1)[None] for v in (k, k + t, k + t + 1))
    f = [x.astype(np.float32) / np.float32(255) for x in (lo, at, over)]
    for x, y in ((lo, at), (at, lo)):
        assert not cmp.failing_codes(x, y, shift_radius=0, tolerance=t).any()
    for x, y in ((f[0], f[1]), (f[1], f[0])):
        assert not cmp.failing_pixels(x, y, shift_radius=0, tolerance=t / 255.0).any()
    for x, y in ((lo, over), (over, lo)):
        assert cmp.failing_codes(x, y, shift_radius=0, tolerance=t).all()
    for x, y in ((f[0], f[2]), (f[2], f[0])):
        assert cmp.failing_pixels(x, y, shift_radius=0, tolerance=t / 255.0).all()


@examples
@given(sizes, st.floats(0, 1), st.floats(0, 1), thresholds)
def test_constant_images_never_nan(shape, u, v, th):
    a = cmp.quantize(np.full((*shape, 3), u, np.float32))
    b = cmp.quantize(np.full((*shape, 3), v, np.float32))
    cov = np.ones(shape, bool)
    _finite_in_range(cmp.compare(a, cov, b, cov, th))
    assert cmp.compare(a, cov, a, cov, th).ssim == pytest.approx(1.0, abs=1e-6)


@examples
@given(pairs(), thresholds)
def test_all_background_is_identical_by_definition(pair, th):
    (a, ca), (b, cb) = pair
    empty = np.zeros_like(ca)
    result = cmp.compare(a, empty, b, empty, th)
    assert Rule.of_thresholds(th).passes(result) and result.ssim == 1.0 and result.region_pixels == 0
    assert result.failing_fraction == 0.0 and result.failing_count == 0


@examples
@given(image_and_coverage(), st.data())
def test_one_pixel_object(ic, data):
    image, _ = ic
    h, w = image.shape[:2]
    cov = np.zeros((h, w), bool)
    cov[data.draw(st.integers(0, h - 1)), data.draw(st.integers(0, w - 1))] = True
    other = image[::-1, ::-1].copy()
    _finite_in_range(cmp.compare(image, cov, other, cov, THRESHOLDS))
    assert Rule.of_thresholds(THRESHOLDS).passes(cmp.compare(image, cov, image, cov, THRESHOLDS))


@pytest.mark.parametrize("shape", [(1, 1), (2, 2), (1, 7), (5, 3), (10, 10)])
def test_images_smaller_than_the_window(shape):
    rng = np.random.default_rng(0)
    a = cmp.quantize(rng.random((*shape, 3), dtype=np.float32))
    b = cmp.quantize(rng.random((*shape, 3), dtype=np.float32))
    cov = np.ones(shape, bool)
    _finite_in_range(cmp.compare(a, cov, b, cov, THRESHOLDS))
    assert cmp.compare(a, cov, a, cov, THRESHOLDS).ssim == pytest.approx(1.0, abs=1e-6)
    assert math.isfinite(cmp.structural_similarity(a, b))


special = st.sampled_from([np.nan, np.inf, -np.inf, 0.0, 1.0, -3.0, 7.0, 0.5])


@examples
@given(st.tuples(st.integers(1, 12), st.integers(1, 12)).flatmap(
    lambda s: hnp.arrays(np.float32, (*s, 3), elements=special)))
def test_quantize_nan_and_inf(color):
    q = cmp.quantize(color)
    assert q.dtype == np.float32 and np.isfinite(q).all()
    assert (q >= 0).all() and (q <= 1).all()
    assert np.array_equal(np.round(q * 255), q * 255)  # exactly 8-bit levels
    assert (q[np.isnan(color)] == 0).all() and (q[color == np.inf] == 1).all() and (q[color == -np.inf] == 0).all()


@examples
@given(st.tuples(st.integers(1, 16), st.integers(1, 16)).flatmap(lambda s: st.tuples(
    hnp.arrays(np.float32, (*s, 3), elements=special), hnp.arrays(np.float32, (*s, 3), elements=special),
    hnp.arrays(np.bool_, s))), thresholds)
def test_nonfinite_renders_compare_finite_after_quantisation(arrays, th):
    a, b, cov = arrays
    _finite_in_range(cmp.compare(cmp.quantize(a), cov, cmp.quantize(b), cov, th))


def test_monotone_under_growing_noise():
    """More noise never scores better: SSIM falls and the failing fraction grows (fixed seeds, means)."""
    y, x = np.mgrid[0:64, 0:64] / 63.0
    base = np.stack([0.2 + 0.6 * x, 0.3 + 0.4 * y, 0.5 + 0.3 * x * y], axis=2).astype(np.float32)
    ref = cmp.quantize(base)
    cov = np.zeros((64, 64), bool)
    cov[8:56, 8:56] = True
    levels = (0.0, 0.005, 0.02, 0.05, 0.1, 0.3)
    ssim, failing = [], []
    for sigma in levels:
        s, f = [], []
        for seed in range(4):
            noise = np.random.default_rng(seed).normal(0, sigma, base.shape).astype(np.float32)
            r = cmp.compare(cmp.quantize(base + noise), cov, ref, cov, THRESHOLDS)
            s.append(r.ssim)
            f.append(r.failing_fraction)
        ssim.append(np.mean(s))
        failing.append(np.mean(f))
    assert ssim[0] == pytest.approx(1.0) and failing[0] == 0
    assert all(later < earlier for earlier, later in zip(ssim, ssim[1:])), ssim
    assert all(later >= earlier for earlier, later in zip(failing, failing[1:])), failing
    assert failing[-1] > 0.5 and ssim[-1] < 0.5
