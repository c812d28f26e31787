"""Comparing a student's render with the reference: SSIM, the tolerance gate, the verdict.

Images are float arrays of shape (h, w, 3) in [0, 1], already quantised to 8 bits (what a
screen shows); coverage masks are (h, w) bool. Only the object's region is compared: the
union of both coverages, dilated, never the empty background that would inflate SSIM.

SSIM is the score a student sees, but a threshold on it cannot decide pass/fail: a
half-pixel raster shift of a correct shader scores 0.980 while a 25 % shininess mistake
scores 0.992 (../shared/NOTES.md). The decision is the shift-tolerant tolerance gate
(Filament imagediff's maxAbsDiff + shiftRadius + maxFailingPixelsFraction, dEQP's
threshold-with-position-deviation compare), with an SSIM floor beside it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .scene import Thresholds

SSIM_SIGMA = 1.5
SSIM_TRUNCATE = 3.5  # scikit-image's: an 11x11 Gaussian window at sigma 1.5
SSIM_K1, SSIM_K2 = 0.01, 0.03
REGION_MARGIN = 2  # pixels of background kept around the object
_SSIM_PAD = int(SSIM_TRUNCATE * SSIM_SIGMA + 0.5)


def _check_image(name: str, a: np.ndarray) -> np.ndarray:
    a = np.asarray(a)
    if a.ndim != 3 or a.shape[2] != 3:
        raise ValueError(f"{name} must have shape (h, w, 3), got {a.shape}")
    if not np.issubdtype(a.dtype, np.floating):
        raise ValueError(f"{name} must be a float image in [0, 1] (got {a.dtype}); divide integer images first")
    return a


def quantize(color: np.ndarray) -> np.ndarray:
    """What a screen shows: clamp to [0, 1], round to 8 bits. NaN becomes 0 (counted elsewhere)."""
    c = np.nan_to_num(np.asarray(color, dtype=np.float32), nan=0.0, posinf=1.0, neginf=0.0)
    return np.round(np.clip(c, 0.0, 1.0) * 255.0) / np.float32(255.0)


def object_region(coverage_a: np.ndarray, coverage_b: np.ndarray, margin: int = REGION_MARGIN) -> np.ndarray:
    """The union of two coverages, dilated by ``margin`` pixels (a square neighbourhood)."""
    if coverage_a.shape != coverage_b.shape:
        raise ValueError(f"coverage shapes differ: {coverage_a.shape} vs {coverage_b.shape}")
    union = np.logical_or(coverage_a, coverage_b)
    if margin <= 0 or not union.any():
        return union
    # margin 3x3 dilations equal one (2m+1)^2 box dilation (outside counts as False): done
    # on the padded bounding box only, with shifted maxima (10x faster than binary_dilation)
    rows, cols = _bbox(union, margin)
    out = np.zeros_like(union)
    out[rows, cols] = _box_filter(union[rows, cols], margin, np.maximum)
    return out


def _box_filter(a: np.ndarray, radius: int, op) -> np.ndarray:
    """Running min or max (``op``) over a (2r+1)^2 window of the first two axes.

    Separable and exact. The window is clipped at the image border, which for min/max
    equals ndimage's ``mode="nearest"`` (a replicated edge value is already in the
    window) and, for max over booleans, padding with False. Shifted element-wise extrema
    over whole arrays cost a few passes over memory, where ndimage.minimum_filter walks
    each line in C through a double buffer (measured 2.6 ms against 0.3 ms at 212x212x3).
    """
    out = a.copy()
    for axis in (0, 1):
        src = out.copy() if radius else out
        lo, hi = [slice(None)] * a.ndim, [slice(None)] * a.ndim
        for k in range(1, radius + 1):
            lo[axis], hi[axis] = slice(k, None), slice(None, -k)
            op(out[tuple(lo)], src[tuple(hi)], out=out[tuple(lo)])  # neighbour k before
            op(out[tuple(hi)], src[tuple(lo)], out=out[tuple(hi)])  # neighbour k after
    return out


def _bbox(mask: np.ndarray, pad: int):
    rows, cols = np.nonzero(mask.any(axis=1))[0], np.nonzero(mask.any(axis=0))[0]
    r0, r1 = max(rows[0] - pad, 0), min(rows[-1] + pad + 1, mask.shape[0])
    c0, c1 = max(cols[0] - pad, 0), min(cols[-1] + pad + 1, mask.shape[1])
    return slice(r0, r1), slice(c0, c1)


def ssim_map(image: np.ndarray, reference: np.ndarray, *, data_range: float) -> np.ndarray:
    """Per-pixel SSIM averaged over channels (Wang et al. 2004), shape (h, w).

    Gaussian window sigma 1.5 truncated at 3.5 sigma, population covariance, K1 = 0.01,
    K2 = 0.03, reflect padding: numerically scikit-image's
    ``structural_similarity(gaussian_weights=True, sigma=1.5, use_sample_covariance=False,
    channel_axis=-1, full=True)`` map, computed for all channels at once in float32.

    References
    ----------
    Z. Wang, A. C. Bovik, H. R. Sheikh, E. P. Simoncelli, "Image quality assessment: from
    error visibility to structural similarity", IEEE Trans. Image Process. 13(4), 2004.
    """
    x = _check_image("image", image).astype(np.float32, copy=False)
    y = _check_image("reference", reference).astype(np.float32, copy=False)
    if x.shape != y.shape:
        raise ValueError(f"image shapes differ: {x.shape} vs {y.shape}")
    if not data_range or data_range <= 0:
        raise ValueError("data_range must be given and positive")

    # one filter call over the five moment images stacked: all channels at once, float32
    mx, my, xx, yy, xy = _blur(np.stack([x, y, x * x, y * y, x * y]))
    return _ssim_from_moments(mx, my, xx - mx * mx, yy - my * my, xy - mx * my, data_range)


def _blur(a: np.ndarray) -> np.ndarray:
    """scikit-image's SSIM window over the two image axes of a (..., h, w, c) stack."""
    from scipy import ndimage  # here, not at import: the CLI's parent never compares (1.1 s of start-up)

    sigma = (0,) * (a.ndim - 3) + (SSIM_SIGMA, SSIM_SIGMA, 0)
    return ndimage.gaussian_filter(a, sigma=sigma, truncate=SSIM_TRUNCATE, mode="reflect")


def _ssim_from_moments(mx, my, vx, vy, cxy, data_range: float) -> np.ndarray:
    c1, c2 = (SSIM_K1 * data_range) ** 2, (SSIM_K2 * data_range) ** 2
    s = ((2 * mx * my + c1) * (2 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2))
    return (s[..., 0] + s[..., 1] + s[..., 2]) / np.float32(3.0)


@dataclass(frozen=True)
class ReferenceStats:
    """A reference image's windowed mean and mean square, computed once over the full frame.

    A grading worker compares many renders with the same reference: keeping two of the
    five filtered moments saves 2 of 5 filter passes per comparison. At
    every pixel of a compared region the window lies inside the padded bounding box (or
    reflects at the image border exactly as the full-frame filter does), so the cropped
    full-frame values equal the ones filtered on the crop.
    """

    mean: np.ndarray  # (h, w, 3) float32
    mean_square: np.ndarray


def reference_stats(reference: np.ndarray) -> ReferenceStats:
    y = _check_image("reference", reference).astype(np.float32, copy=False)
    my, yy = _blur(np.stack([y, y * y]))
    return ReferenceStats(my, yy)


def structural_similarity(image: np.ndarray, reference: np.ndarray, region: np.ndarray | None = None, *,
                          data_range: float = 1.0) -> float:
    """Mean SSIM over ``region`` (all pixels when None); 1.0 for an empty region.

    Only the region's bounding box, padded by the window radius, is filtered: the
    result equals the full-image map averaged over the region.
    """
    if region is None:
        region = np.ones(image.shape[:2], bool)
    if not region.any():
        return 1.0
    rows, cols = _bbox(region, _SSIM_PAD)
    s = ssim_map(image[rows, cols], reference[rows, cols], data_range=data_range)
    return float(np.clip(s[region[rows, cols]].mean(), -1.0, 1.0))


def failing_pixels(image: np.ndarray, reference: np.ndarray, *, shift_radius: int, tolerance: float) -> np.ndarray:
    """The shift-tolerant tolerance gate, both ways; True where a pixel fails.

    A pixel passes if every channel lies within the other image's min-max over its
    (2r+1)^2 neighbourhood, widened by ``tolerance`` (same units as the images). Checked
    in both directions, so a thin feature missing from either image is caught and the
    result is symmetric in its arguments.
    """
    a = _check_image("image", image)
    b = _check_image("reference", reference)

    def outside(x, y):
        lo = _box_filter(y, shift_radius, np.minimum) - tolerance
        hi = _box_filter(y, shift_radius, np.maximum) + tolerance
        out = (x < lo) | (x > hi)
        return out[..., 0] | out[..., 1] | out[..., 2]  # 4x faster than .any(axis=2) on bools

    return outside(a, b) | outside(b, a)


@dataclass(frozen=True)
class Comparison:
    ssim: float
    failing_fraction: float
    failing_count: int
    region_pixels: int
    passed: bool
    reason: str  # empty when passed
    failing: np.ndarray  # (h, w) bool, inside the region
    region: np.ndarray  # (h, w) bool


def compare(image: np.ndarray, coverage: np.ndarray, reference: np.ndarray, reference_coverage: np.ndarray,
            thresholds: Thresholds, stats=None) -> Comparison:
    """Score one render against its reference and decide pass/fail by the scene's rule.

    ``stats`` (:func:`reference_stats` of the same reference, or a callable returning
    them on demand) skips refiltering the reference; the result is the same to float32
    rounding.
    """
    region = object_region(coverage, reference_coverage)
    n = int(np.count_nonzero(region))
    if n == 0:
        # neither image shows the object: nothing to compare, identical by definition
        empty = np.zeros_like(region)
        return Comparison(1.0, 0.0, 0, 0, True, "", empty, region)
    rows, cols = _bbox(region, max(_SSIM_PAD, thresholds.shift_radius))
    a, b, r = image[rows, cols], reference[rows, cols], region[rows, cols]
    if np.array_equal(a, b):
        # identical crops: every window is identical, so SSIM is exactly 1 and no pixel
        # fails (what the filters would compute, bit for bit); a re-graded solution or a
        # student whose render matches exactly skips the filters
        empty = np.zeros_like(region)
        return Comparison(1.0, 0.0, 0, n, True, "", empty, region)
    fail = np.zeros_like(region)
    fail[rows, cols] = failing_pixels(a, b, shift_radius=thresholds.shift_radius,
                                      tolerance=thresholds.tolerance / 255.0) & r
    count = int(np.count_nonzero(fail))
    fraction = count / n
    # SSIM is exactly 1.0 wherever the whole window holds identical pixels (equal moments make
    # numerator and denominator equal bit for bit), so only the part of the crop within a
    # window radius of a differing pixel is filtered, with a second radius of real context
    # around it so that no value there depends on where the sub-crop ends.
    s = np.ones(r.shape, np.float32)
    sr, sc = _bbox((a != b).any(axis=2), 2 * _SSIM_PAD)
    if stats is None:
        s[sr, sc] = ssim_map(a[sr, sc], b[sr, sc], data_range=1.0)
    else:
        if callable(stats):  # computed only when the crops differ
            stats = stats()
        x, y = a[sr, sc].astype(np.float32, copy=False), b[sr, sc].astype(np.float32, copy=False)
        mx, xx, xy = _blur(np.stack([x, x * x, x * y]))
        whole = (slice(rows.start + sr.start, rows.start + sr.stop), slice(cols.start + sc.start, cols.start + sc.stop))
        my, yy = stats.mean[whole], stats.mean_square[whole]
        s[sr, sc] = _ssim_from_moments(mx, my, xx - mx * mx, yy - my * my, xy - mx * my, 1.0)
    inner = _bbox((a != b).any(axis=2), _SSIM_PAD)  # values beyond it came from a reflected sub-crop edge
    keep = np.ones(r.shape, bool)
    keep[inner] = False
    s[keep] = 1.0
    score = float(np.clip(s[r].mean(), -1.0, 1.0))
    reasons = []
    if fraction > thresholds.max_failing_fraction:
        reasons.append(f"{100 * fraction:.1f} % of the object's pixels differ from the reference "
                       f"(allowed {100 * thresholds.max_failing_fraction:.1f} %)")
    if score < thresholds.min_ssim:
        reasons.append(f"SSIM {score:.3f} is below {thresholds.min_ssim:.3f}")
    return Comparison(score, fraction, count, n, not reasons, "; ".join(reasons), fail, region)
