"""Our vectorised float64 SSIM and the fast gate against their references.

scikit-image's ``structural_similarity`` (Wang et al. 2004 settings: Gaussian window,
sigma 1.5, population covariance) on float64 input is the definition we claim to compute
(on float32 input it computes in float32, and its map moves by up to 1.8e-4); ndimage's
min/max and dilation filters define the gate and the region. Inputs are real stored
reference renders and perturbations of them (shifts, a material change, noise).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage
from skimage.metrics import structural_similarity as sk_ssim

from grader import compare as cmp
from grader.images import read_reference_png
from grader.rule import Rule
from grader.course.model import Thresholds

IMAGES = Path(__file__).resolve().parent.parent / "reference" / "images"
PNGS = sorted(IMAGES.glob("*/*.png"))
SK = dict(gaussian_weights=True, sigma=1.5, use_sample_covariance=False, data_range=1.0, channel_axis=-1)
PAD = 5  # scikit-image crops (win_size - 1) // 2 = 5 pixels before averaging


def _pairs():
    rng = np.random.default_rng(6)
    for path in PNGS[::3]:
        ref, cov = read_reference_png(path)
        shifted = np.roll(ref, 1, axis=1)
        darker = cmp.quantize(ref * np.float32(0.93))
        noisy = cmp.quantize(ref + rng.normal(0, 0.02, ref.shape).astype(np.float32))
        for name, img in (("shift", shifted), ("darker", darker), ("noise", noisy)):
            yield f"{path.parent.name}/{path.stem}/{name}", img, ref, cov, np.roll(cov, 1, axis=1) if name == "shift" else cov


CASES = list(_pairs())


def test_there_are_real_renders_to_check():
    assert len(CASES) >= 9


def _sk(img, ref, **kw):
    return sk_ssim(img.astype(np.float64), ref.astype(np.float64), **SK, **kw)


@pytest.mark.parametrize("name,img,ref,cov,img_cov", CASES[:6], ids=[c[0] for c in CASES[:6]])
def test_map_equals_skimage_full_map(name, img, ref, cov, img_cov):
    _, sk_map = _sk(img, ref, full=True)
    ours = cmp.ssim_map(img, ref, data_range=1.0)
    assert ours.dtype == np.float64
    np.testing.assert_allclose(ours, sk_map.mean(axis=2), atol=1e-12, rtol=0)


def test_float32_moments_would_miss_the_float64_map():
    """Why float64: scikit-image's own float32 computation is 1e-5 or more off (not vacuous)."""
    worst = 0.0
    for _, img, ref, _, _ in CASES[:6]:
        _, m32 = sk_ssim(img, ref, full=True, **SK)
        _, m64 = _sk(img, ref, full=True)
        worst = max(worst, float(np.abs(m32 - m64).max()))
    assert worst > 1e-5


@pytest.mark.parametrize("name,img,ref,cov,img_cov", CASES, ids=[c[0] for c in CASES])
def test_region_score_equals_skimage_on_the_same_region(name, img, ref, cov, img_cov):
    region = cmp.object_region(img_cov, cov)
    rows, cols = cmp._bbox(region, PAD)
    # scikit-image on the object's crop, its map averaged over the region's pixels
    _, sk_map = _sk(img[rows, cols], ref[rows, cols], full=True)
    expected = sk_map.mean(axis=2)[region[rows, cols]].mean()
    got = cmp.structural_similarity(img, ref, region)
    assert abs(got - expected) <= 1e-12  # the issue asks for 1e-6; float64 gives rounding
    th = Thresholds(3, 1, 0.01, 0.9)
    plain = cmp.compare(img, img_cov, ref, cov, th)
    cached = cmp.compare(img, img_cov, ref, cov, th, stats=cmp.reference_stats(ref))
    assert abs(plain.ssim - expected) <= 1e-12
    assert abs(cached.ssim - expected) <= 1e-12
    assert cached.failing_count == plain.failing_count
    assert Rule.of_thresholds(th).passes(cached) == Rule.of_thresholds(th).passes(plain)


def test_mean_over_uncropped_region_equals_skimage_mssim():
    _, img, ref, _, _ = CASES[1]
    region = np.zeros(ref.shape[:2], bool)
    region[PAD:-PAD, PAD:-PAD] = True
    assert abs(cmp.structural_similarity(img, ref, region) - _sk(img, ref)) <= 1e-12


def test_ssim_can_fail():
    """Different images score visibly below 1 in both implementations (the check is not vacuous)."""
    _, img, ref, cov, _ = CASES[1]
    assert cmp.structural_similarity(img, ref, cmp.object_region(cov, cov)) < 0.999


def _gate_reference(a, b, r, tol_codes):
    """The gate's definition on 8-bit codes, with ndimage's filters: a channel fails when it lies
    more than ``tol_codes`` outside the other image's neighbourhood range."""
    size = (2 * r + 1, 2 * r + 1, 1)
    a, b = (np.rint(x * 255).astype(np.int16) for x in (a, b))

    def outside(x, y):
        lo = ndimage.minimum_filter(y, size=size, mode="nearest") - tol_codes
        hi = ndimage.maximum_filter(y, size=size, mode="nearest") + tol_codes
        return ((x < lo) | (x > hi)).any(axis=2)

    return outside(a, b) | outside(b, a)


@pytest.mark.parametrize("radius", [0, 1, 2])
def test_fast_gates_equal_ndimage_filters(radius):
    for _, img, ref, cov, img_cov in CASES[:6]:
        expected = _gate_reference(img, ref, radius, 3)
        np.testing.assert_array_equal(cmp.failing_pixels(img, ref, shift_radius=radius, tolerance=3 / 255), expected)
        codes = [np.rint(x * 255).astype(np.uint8) for x in (img, ref)]
        np.testing.assert_array_equal(cmp.failing_codes(*codes, shift_radius=radius, tolerance=3), expected)
    assert expected.any()


@pytest.mark.parametrize("margin", [1, 2, 3])
def test_fast_region_equals_binary_dilation(margin):
    for _, _, _, cov, img_cov in CASES[:6]:
        union = cov | img_cov
        expected = ndimage.binary_dilation(union, structure=np.ones((3, 3), bool), iterations=margin)
        np.testing.assert_array_equal(cmp.object_region(img_cov, cov, margin), expected)
    edge = np.zeros((16, 16), bool)
    edge[0, 0] = edge[15, 7] = True  # touching the border: nothing wraps or pads wrongly
    np.testing.assert_array_equal(cmp.object_region(edge, edge, 2),
                                  ndimage.binary_dilation(edge, structure=np.ones((3, 3), bool), iterations=2))


def test_identical_crops_shortcut_equals_the_filters():
    """compare() skips the filters when the crops are identical; the full computation agrees exactly."""
    _, _, ref, cov, _ = CASES[0]
    th = Thresholds(3, 1, 0.01, 0.9)
    result = cmp.compare(ref, cov, ref, cov, th)
    region = cmp.object_region(cov, cov)
    assert result.ssim == 1.0 and result.failing_count == 0 and Rule.of_thresholds(th).passes(result)
    assert cmp.structural_similarity(ref, ref, region) == 1.0
    assert not cmp.failing_pixels(ref, ref, shift_radius=1, tolerance=0.0).any()
    _, sk_map = sk_ssim(ref, ref, full=True, **SK)
    assert sk_map.min() == 1.0


@pytest.mark.parametrize("path", PNGS[::4], ids=[f"{p.parent.name}/{p.stem}" for p in PNGS[::4]])
def test_filtering_only_near_differences_equals_the_whole_crop(path):
    """compare() filters only the sub-crop near differing pixels (SSIM is 1 elsewhere): the
    score must equal the mean of the map filtered over the whole crop, to rounding (the
    GEMM's summation order depends on where a block starts, so not bit for bit)."""
    ref, cov = read_reference_png(path)
    th = Thresholds(tolerance=3, shift_radius=1, max_failing_fraction=0.01, min_ssim=0.9)
    rows_idx = np.nonzero(cov.any(axis=1))[0]
    local = ref.copy()
    r0 = rows_idx[len(rows_idx) // 2]
    local[r0:r0 + 6] = cmp.quantize(local[r0:r0 + 6] * np.float32(0.8))  # a band across the object
    speckle = ref.copy()
    speckle[(np.random.default_rng(3).random(cov.shape) < 0.002) & cov] = 1.0  # scattered single pixels
    for img in (local, speckle, np.roll(ref, 1, axis=0)):
        region = cmp.object_region(cov, cov)
        rows, cols = cmp._bbox(region, PAD)
        full = cmp.ssim_map(img[rows, cols], ref[rows, cols], data_range=1.0)
        expected = float(np.clip(full[region[rows, cols]].mean(), -1.0, 1.0))
        assert expected < 0.9999  # each perturbation really changes the score
        for stats in (None, cmp.reference_stats(ref)):
            assert abs(cmp.compare(img, cov, ref, cov, th, stats=stats).ssim - expected) <= 1e-13


def test_large_crops_filtered_in_bands_give_the_same_score(monkeypatch):
    """compare() filters a large crop in bands of rows (a 4096x4096 one must fit a worker's memory):
    with bands forced down to 32 rows the score equals the one-band score to rounding."""
    _, img, ref, cov, img_cov = CASES[1]
    th = Thresholds(3, 1, 0.01, 0.9)
    stats = cmp.reference_stats(ref, th)
    whole = [cmp.compare(img, img_cov, ref, cov, th, stats=s).ssim for s in (None, stats)]
    monkeypatch.setattr(cmp, "_BAND_VALUES", 15 * 32)  # 32 rows a band, whatever the width
    banded = [cmp.compare(img, img_cov, ref, cov, th, stats=s).ssim for s in (None, stats)]
    assert whole[0] < 0.999
    for w, b in zip(whole, banded):
        assert abs(w - b) <= 1e-13
