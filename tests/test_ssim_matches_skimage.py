"""Our vectorised float32 SSIM and the fast gate against their references.

scikit-image's ``structural_similarity`` (Wang et al. 2004 settings: Gaussian window,
sigma 1.5, population covariance) is the definition we claim to compute; ndimage's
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
from grader.scene import Thresholds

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


@pytest.mark.parametrize("name,img,ref,cov,img_cov", CASES[:6], ids=[c[0] for c in CASES[:6]])
def test_map_equals_skimage_full_map(name, img, ref, cov, img_cov):
    _, sk_map = sk_ssim(img, ref, full=True, **SK)
    ours = cmp.ssim_map(img, ref, data_range=1.0)
    assert ours.dtype == np.float32
    np.testing.assert_allclose(ours, sk_map.mean(axis=2), atol=1e-6, rtol=0)


@pytest.mark.parametrize("name,img,ref,cov,img_cov", CASES, ids=[c[0] for c in CASES])
def test_region_score_equals_skimage_on_the_same_region(name, img, ref, cov, img_cov):
    region = cmp.object_region(img_cov, cov)
    rows, cols = cmp._bbox(region, PAD)
    # scikit-image on the object's crop, its map averaged over the region's pixels
    _, sk_map = sk_ssim(img[rows, cols], ref[rows, cols], full=True, **SK)
    expected = sk_map.mean(axis=2)[region[rows, cols]].mean()
    got = cmp.structural_similarity(img, ref, region)
    assert abs(got - expected) <= 1e-6
    th = Thresholds(3, 1, 0.01, 0.9)
    plain = cmp.compare(img, img_cov, ref, cov, th)
    cached = cmp.compare(img, img_cov, ref, cov, th, stats=cmp.reference_stats(ref))
    assert abs(plain.ssim - expected) <= 1e-6
    assert abs(cached.ssim - expected) <= 1e-6
    assert cached.failing_count == plain.failing_count and cached.passed == plain.passed


def test_mean_over_uncropped_region_equals_skimage_mssim():
    _, img, ref, _, _ = CASES[1]
    region = np.zeros(ref.shape[:2], bool)
    region[PAD:-PAD, PAD:-PAD] = True
    assert abs(cmp.structural_similarity(img, ref, region) - sk_ssim(img, ref, **SK)) <= 1e-6


def test_ssim_can_fail():
    """Different images score visibly below 1 in both implementations (the check is not vacuous)."""
    _, img, ref, cov, _ = CASES[1]
    assert cmp.structural_similarity(img, ref, cmp.object_region(cov, cov)) < 0.999


def _gate_reference(a, b, r, tol):
    size = (2 * r + 1, 2 * r + 1, 1)

    def outside(x, y):
        lo = ndimage.minimum_filter(y, size=size, mode="nearest") - tol
        hi = ndimage.maximum_filter(y, size=size, mode="nearest") + tol
        return ((x < lo) | (x > hi)).any(axis=2)

    return outside(a, b) | outside(b, a)


@pytest.mark.parametrize("radius", [0, 1, 2])
def test_fast_gate_equals_ndimage_filters(radius):
    for _, img, ref, cov, img_cov in CASES[:6]:
        fast = cmp.failing_pixels(img, ref, shift_radius=radius, tolerance=3 / 255)
        np.testing.assert_array_equal(fast, _gate_reference(img, ref, radius, 3 / 255))
    assert fast.any()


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
    result = cmp.compare(ref, cov, ref, cov, Thresholds(3, 1, 0.01, 0.9))
    region = cmp.object_region(cov, cov)
    assert result.ssim == 1.0 and result.failing_count == 0 and result.passed
    assert cmp.structural_similarity(ref, ref, region) == 1.0
    assert not cmp.failing_pixels(ref, ref, shift_radius=1, tolerance=0.0).any()
    _, sk_map = sk_ssim(ref, ref, full=True, **SK)
    assert sk_map.min() == 1.0


@pytest.mark.parametrize("path", PNGS[::4], ids=[f"{p.parent.name}/{p.stem}" for p in PNGS[::4]])
def test_filtering_only_near_differences_is_bit_exact(path):
    """compare() filters only the sub-crop near differing pixels (SSIM is exactly 1 elsewhere):
    the score must equal, bit for bit, the mean of the map filtered over the whole crop."""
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
        for stats in (None, cmp.reference_stats(ref)):
            assert cmp.compare(img, cov, ref, cov, th, stats=stats).ssim == expected
