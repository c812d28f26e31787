"""Comparing a student's render with the reference: SSIM and the tolerance gate, as numbers.

Images are float arrays of shape (h, w, 3) in [0, 1], already quantised to 8 bits (what a
screen shows); coverage masks are (h, w) bool. Only the object's region is compared: the
union of both coverages, dilated, never the empty background that would inflate SSIM.

SSIM is the score a student sees, but a threshold on it cannot decide pass/fail: a
half-pixel raster shift of a correct shader scores 0.980 while a 25 % shininess mistake
scores 0.992 (measured on a UV sphere; docs/accuracy.md). The decision is the shift-tolerant tolerance gate
(Filament imagediff's maxAbsDiff + shiftRadius + maxFailingPixelsFraction, dEQP's
threshold-with-position-deviation compare), with an SSIM floor beside it. This module only
measures (:func:`compare` returns metrics); :class:`grader.rule.Rule` decides.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .course.model import Thresholds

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
    """What a screen shows: clamp to [0, 1], round to 8 bits. NaN becomes 0 (counted elsewhere).

    fmax/fmin clamp and send NaN to 0 (+inf to 1, -inf to 0) in one pass each; in place
    after the first, 2.4x faster than nan_to_num, clip and round (0.14 against 0.35 ms at 256^2).
    """
    q = np.fmax(np.asarray(color, dtype=np.float32), np.float32(0.0))
    np.fmin(q, np.float32(1.0), out=q)
    q *= np.float32(255.0)
    np.rint(q, out=q)
    q /= np.float32(255.0)
    return q


def nonfinite_pixels(color: np.ndarray) -> np.ndarray:
    """(h, w) bool: where any channel of a render is NaN or infinite (quantize hides them)."""
    finite = np.isfinite(color)
    return ~(finite[..., 0] & finite[..., 1] & finite[..., 2])  # 6x faster than .all(axis=2)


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
    """Per-pixel SSIM averaged over channels (Wang et al. 2004), shape (h, w), float64.

    Gaussian window sigma 1.5 truncated at 3.5 sigma, population covariance, K1 = 0.01,
    K2 = 0.03, reflect padding: scikit-image's ``structural_similarity(gaussian_weights=True,
    sigma=1.5, use_sample_covariance=False, channel_axis=-1, full=True)`` map for float64
    input, to rounding (about 1e-15), computed for all channels at once.

    Float64 on purpose: SSIM subtracts squared means from mean squares, and in float32 that
    cancellation moves the map by up to 1.8e-4 (scikit-image's own result for float32
    input, measured on the mistake corpus; docs/performance.md). The banded-GEMM window
    makes float64 cost less than scipy's float32 filter did.

    References
    ----------
    Z. Wang, A. C. Bovik, H. R. Sheikh, E. P. Simoncelli, "Image quality assessment: from
    error visibility to structural similarity", IEEE Trans. Image Process. 13(4), 2004.
    """
    image, reference = _check_image("image", image), _check_image("reference", reference)
    if image.shape != reference.shape:
        raise ValueError(f"image shapes differ: {image.shape} vs {reference.shape}")
    if not data_range or data_range <= 0:
        raise ValueError("data_range must be given and positive")
    m = _moments(image, reference, "x xx xy y yy")
    mx, xx, xy, my, yy = (m[:, k:k + 3] for k in range(0, 15, 3))
    c1, c2 = _ssim_constants(data_range)
    q = _ssim_halves(mx, xx, xy, my, *_reference_terms(my, yy, c1, c2), c1, c2)
    return (q[:, 0] + q[:, 1] + q[:, 2]) * (4.0 / 3.0)


# --- the SSIM window -----------------------------------------------------------------------------
#
# Filtered quantities are float64 planes laid out (h, k, w): plane k is [:, k, :], one
# channel of one moment. Both passes are then matrix products over the whole stack, and
# the element-wise formula runs over rows of w contiguous values (over interleaved
# (h, w, k) arrays numpy ran it three values at a time, 15x slower).

def _gaussian_taps() -> np.ndarray:
    """scipy.ndimage's taps for sigma 1.5, truncate 3.5: 11 of them, normalised in float64."""
    x = np.arange(-_SSIM_PAD, _SSIM_PAD + 1, dtype=np.float64)
    phi = np.exp(-0.5 / (SSIM_SIGMA * SSIM_SIGMA) * x * x)
    return phi / phi.sum()


_BLOCK = 8  # outputs per GEMM: the fastest of 8, 16, 32 along both axes of 200^2 crops (docs/performance.md)
_BAND = np.zeros((_BLOCK, _BLOCK + 2 * _SSIM_PAD))  # _BLOCK outputs from _BLOCK + 10 inputs
for _i in range(_BLOCK):
    _BAND[_i, _i:_i + 2 * _SSIM_PAD + 1] = _gaussian_taps()
_BAND_T = np.ascontiguousarray(_BAND.T)


def _padded(shape: tuple, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """A buffer with room for ``shape`` at [pad, pad + n) along ``axis`` and whole blocks, and that part."""
    n = shape[axis]
    size = -(-n // _BLOCK) * _BLOCK + 2 * _SSIM_PAD
    buffer = np.empty(shape[:axis] + (size,) + shape[axis + 1:])
    return buffer, buffer[(slice(None),) * axis + (slice(_SSIM_PAD, _SSIM_PAD + n),)]


def _reflect_edges(buffer: np.ndarray, n: int, axis: int) -> None:
    """Fill the pads around [pad, pad + n) along ``axis`` as ndimage's mode="reflect" reads
    them (d c b a | a b c d | d c b a, repeating when n < pad), and zero the rest."""
    def at(s):
        return (slice(None),) * axis + (s,)

    i = np.concatenate([np.arange(-_SSIM_PAD, 0), np.arange(n, n + _SSIM_PAD)]) % (2 * n)
    src = np.where(i < n, i, 2 * n - 1 - i) + _SSIM_PAD
    buffer[at(slice(0, _SSIM_PAD))] = buffer[at(src[:_SSIM_PAD])]
    buffer[at(slice(n + _SSIM_PAD, n + 2 * _SSIM_PAD))] = buffer[at(src[_SSIM_PAD:])]
    buffer[at(slice(n + 2 * _SSIM_PAD, None))] = 0.0


def _moments(x: np.ndarray, y: np.ndarray | None, terms: str) -> np.ndarray:
    """scikit-image's SSIM window (Gaussian, sigma 1.5, 11 taps, reflect) over products of two
    (h, w, 3) images, as (h, 3 * len(terms), w) float64 planes.

    ``terms`` names the products in order: "x y xx yy xy" gives the windowed means of x, y,
    x*x, y*y and x*y, three channel planes each. The products are formed in float64 (exact
    for float32 input) straight into the first pass's padded buffer. Each pass is a banded
    matrix product: every block of ``_BLOCK`` outputs is one small GEMM of the band with the
    ``_BLOCK + 10`` inputs it reads. BLAS runs them about twice as fast as ndimage's
    line-by-line correlation, and the result equals ``ndimage.gaussian_filter`` in float64
    to rounding (about 3e-16).
    """
    h, w, _ = x.shape
    names = terms.split()
    k = 3 * len(names)
    # the products, planar, at the centre of a buffer padded along w
    first, inner = _padded((h, k, w), 2)
    source = {"x": x.transpose(0, 2, 1)}
    if y is not None:
        source["y"] = y.transpose(0, 2, 1)
    for i, name in enumerate(names):
        out = inner[:, 3 * i:3 * i + 3]
        if len(name) == 1:
            out[...] = source[name]
            source[name] = out  # float64 from here on
        else:
            np.multiply(source[name[0]], source[name[1]], out=out, dtype=np.float64)
    _reflect_edges(first, w, 2)
    # along w: one GEMM per block of columns, written into the centre of a buffer padded along h
    width = first.shape[2] - 2 * _SSIM_PAD
    second, across = _padded((h, k, width), 0)
    a, b = first.reshape(h * k, -1), across.reshape(h * k, width)
    for j in range(0, width, _BLOCK):
        np.matmul(a[:, j:j + _BAND.shape[1]], _BAND_T, out=b[:, j:j + _BLOCK])
    _reflect_edges(second, h, 0)
    # along h: one GEMM per block of rows, all in one batched call over a strided view
    flat = second.reshape(second.shape[0], k * width)
    step = flat.strides[0]
    windows = np.lib.stride_tricks.as_strided(flat, ((second.shape[0] - 2 * _SSIM_PAD) // _BLOCK,
                                                     _BAND.shape[1], k * width),
                                              (_BLOCK * step, step, flat.strides[1]), writeable=False)
    out = np.matmul(_BAND, windows)
    return out.reshape(-1, k, width)[:h, :, :w]


def _ssim_halves(mx, xx, xy, my, my2_c1, vy_c2, c1: float, c2: float) -> np.ndarray:
    """A quarter of the SSIM map per channel, (h, 3, w), from the image's windowed mean, mean
    square and product mean with the reference, and the reference's mean, mu^2 + C1 and
    sigma^2 + C2 (the reference's alone, so a worker keeps them).

    SSIM = (2 mx my + C1)(2 cov + C2) / ((mx^2 + my^2 + C1)(var x + var y + C2)); halving
    both numerator factors is exact in binary, so four times this is scikit-image's value
    to rounding while two passes are saved. Mostly in place: each full pass over the planes
    costs about 0.08 ms at 200^2.
    """
    num = mx * my
    cov = np.subtract(xy, num)
    cov += c2 / 2  # cov(x, y) + C2 / 2
    num += c1 / 2  # mx my + C1 / 2
    num *= cov
    den = mx * mx
    var = np.subtract(xx, den, out=cov)
    var += vy_c2  # var x + var y + C2
    den += my2_c1  # mx^2 + my^2 + C1
    den *= var
    num /= den
    return num


def _ssim_constants(data_range: float) -> tuple[float, float]:
    return (SSIM_K1 * data_range) ** 2, (SSIM_K2 * data_range) ** 2


def _reference_terms(my, yy, c1: float, c2: float) -> tuple[np.ndarray, np.ndarray]:
    """The reference's own part of the formula: mean^2 + C1 and variance + C2 (float64 cancels
    yy - my^2 to rounding)."""
    my2 = my * my
    return my2 + c1, (yy - my2) + c2


@dataclass(frozen=True)
class GateBounds:
    """A reference's 8-bit codes and :func:`gate_bounds` for one radius and tolerance."""

    shift_radius: int
    tolerance: int  # in codes
    codes: np.ndarray  # uint8 (h, w, 3)
    low: np.ndarray
    high: np.ndarray


@dataclass(frozen=True)
class ReferenceStats:
    """What a worker keeps of a reference image: its SSIM moments and its gate bounds.

    A grading worker compares many renders with the same reference. The windowed mean,
    mean^2 + C1 and variance + C2 over the full frame save 2 of 5 filtered planes and four
    passes of the formula per comparison; at every pixel of a compared region the window
    lies inside the padded crop (or reflects at the image border exactly as the
    full-frame filter does), so they equal the values filtered on the crop, to rounding.
    With ``thresholds``, the gate's bounds (:func:`gate_bounds`) are kept too: a region
    pixel lies at least ``shift_radius`` inside its crop, so its neighbourhood is the same
    in the frame and in the crop.
    """

    mean: np.ndarray  # (h, 3, w) float64 planes
    mean_squared_c1: np.ndarray  # mean^2 + C1 (data range 1)
    variance_c2: np.ndarray  # windowed variance + C2
    gate: GateBounds | None = None


# stats are kept only up to this size: at 1024^2 they take 84 MB a scene, and above it a
# comparison filters its own crop in bands instead
STATS_MAX_PIXELS = 1024 * 1024


def reference_stats(reference: np.ndarray, thresholds: Thresholds | None = None) -> ReferenceStats | None:
    """What :func:`compare` may reuse of ``reference`` across comparisons, or None for a frame
    larger than STATS_MAX_PIXELS (compare then works without: ``stats=None``)."""
    reference = _check_image("reference", reference)
    if reference.shape[0] * reference.shape[1] > STATS_MAX_PIXELS:
        return None
    m = _moments(reference, None, "x xx")
    mean = m[:, 0:3]
    gate = None
    if thresholds is not None:
        t, radius = int(thresholds.tolerance), thresholds.shift_radius
        codes = _codes(reference)
        gate = GateBounds(radius, t, codes, *gate_bounds(codes, radius, t))
    return ReferenceStats(mean, *_reference_terms(mean, m[:, 3:6], *_ssim_constants(1.0)), gate)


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

    The bounds carry a slack of 1e-6 so that a difference of exactly ``tolerance`` passes
    whatever float rounding did to it (in float32, k/255 - 3/255 lands below (k-3)/255 for
    16 of the 253 values of k); on 8-bit images this is :func:`failing_codes`' verdict.
    """
    a = _check_image("image", image)
    b = _check_image("reference", reference)
    slack = tolerance + 1e-6

    def outside(x, y):
        lo = _box_filter(y, shift_radius, np.minimum) - slack
        hi = _box_filter(y, shift_radius, np.maximum) + slack
        out = (x < lo) | (x > hi)
        return out[..., 0] | out[..., 1] | out[..., 2]  # 4x faster than .any(axis=2) on bools

    return outside(a, b) | outside(b, a)


def gate_bounds(codes: np.ndarray, shift_radius: int, tolerance: int) -> tuple[np.ndarray, np.ndarray]:
    """The range another image's pixel must stay in, per channel, to pass against ``codes``:
    the neighbourhood's min less ``tolerance`` and max plus ``tolerance``, saturated to
    0..255 (a bound that saturates cannot be crossed). uint8, (h, w, 3) each."""
    t = min(max(int(tolerance), 0), 255)
    low = _box_filter(codes, shift_radius, np.minimum)
    np.maximum(low, t, out=low)
    low -= t
    high = _box_filter(codes, shift_radius, np.maximum)
    np.minimum(high, 255 - t, out=high)
    high += t
    return low, high


def _outside(codes: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    out = (codes < low) | (codes > high)
    return out[..., 0] | out[..., 1] | out[..., 2]  # 4x faster than .any(axis=2) on bools


def failing_codes(image: np.ndarray, reference: np.ndarray, *, shift_radius: int, tolerance: int,
                  reference_bounds: tuple | None = None) -> np.ndarray:
    """:func:`failing_pixels` on 8-bit codes (uint8, shape (h, w, 3)), tolerance in codes.

    Exact integer arithmetic, a quarter of the memory traffic of float32: what
    :func:`compare` runs on its quantised images. ``reference_bounds`` are
    :func:`gate_bounds` of the reference with the same radius and tolerance, if known.
    """
    for name, a in (("image", image), ("reference", reference)):
        if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] != 3:
            raise ValueError(f"{name} must be uint8 codes of shape (h, w, 3), got {a.dtype} {a.shape}")
    if reference_bounds is None:
        reference_bounds = gate_bounds(reference, shift_radius, tolerance)
    return (_outside(image, *reference_bounds)
            | _outside(reference, *gate_bounds(image, shift_radius, tolerance)))


def _codes(image: np.ndarray) -> np.ndarray:
    """The 8-bit codes of an image in [0, 1]: exact for quantised input (k/255 in float32 or 64).

    fmax/fmin clamp (NaN becomes 0, as in :func:`quantize`), + 0.5 and truncation round.
    """
    t = image * 255.0
    t += 0.5
    np.fmax(t, 0.0, out=t)
    np.fmin(t, 255.0, out=t)
    return t.astype(np.uint8)


@dataclass(frozen=True)
class Comparison:
    """What :func:`compare` measured: the numbers :class:`grader.rule.Rule` judges, and the masks behind them."""

    ssim: float  # mean SSIM over the region
    failing_fraction: float  # failing_count / region_pixels (0 for an empty region)
    failing_count: int  # region pixels the tolerance gate rejects
    region_pixels: int
    failing: np.ndarray  # (h, w) bool, inside the region
    region: np.ndarray  # (h, w) bool


def compare(image: np.ndarray, coverage: np.ndarray, reference: np.ndarray, reference_coverage: np.ndarray,
            thresholds: Thresholds, stats=None) -> Comparison:
    """Measure one render against its reference: SSIM and the tolerance gate over the object region.

    Parameters
    ----------
    image, reference : ndarray
        (h, w, 3) float images, both already quantised to 8 bits (:func:`quantize`, or read from
        an 8-bit PNG): the gate runs on their 8-bit codes.
    coverage, reference_coverage : ndarray
        (h, w) bool: where each image shows the object; the region compared is their union, dilated.
    thresholds : Thresholds
        The gate's ``tolerance`` and ``shift_radius``; its limits are the rule's
        (:class:`grader.rule.Rule`), not read here.
    stats : ReferenceStats or callable, optional
        :func:`reference_stats` of the same reference, or a callable returning them on demand
        (called only when the crops differ): skips refiltering the reference and, made with the
        scene's thresholds, rebuilding its gate bounds; the result is the same to rounding.

    Returns
    -------
    Comparison
        Metrics only: SSIM, the failing fraction and count, the region's size, and both masks.
    """
    region = object_region(coverage, reference_coverage)
    n = int(np.count_nonzero(region))
    if n == 0:
        # neither image shows the object: nothing to compare, identical by definition
        empty = np.zeros_like(region)
        return Comparison(1.0, 0.0, 0, 0, empty, region)
    rows, cols = _bbox(region, max(_SSIM_PAD, thresholds.shift_radius))
    a = _check_image("image", image)[rows, cols]
    b = _check_image("reference", reference)[rows, cols]
    r = region[rows, cols]
    differs = a != b  # both quantised: a code differs exactly where the value does
    differs = differs[..., 0] | differs[..., 1] | differs[..., 2]
    if not differs.any():
        # identical crops: every window is identical, so SSIM is exactly 1 and no pixel
        # fails; a re-graded solution or a student whose render matches exactly skips the filters
        empty = np.zeros_like(region)
        return Comparison(1.0, 0.0, 0, n, empty, region)
    if callable(stats):  # computed only when the crops differ
        stats = stats()
    radius, t = thresholds.shift_radius, int(thresholds.tolerance)
    gate = stats.gate if stats is not None else None
    if gate is not None and (gate.shift_radius, gate.tolerance) == (radius, t):
        cb, bounds = gate.codes[rows, cols], (gate.low[rows, cols], gate.high[rows, cols])
    else:
        cb, bounds = _codes(b), None
    ca = _codes(a)
    fail = np.zeros_like(region)
    fail[rows, cols] = failing_codes(ca, cb, shift_radius=radius, tolerance=t, reference_bounds=bounds) & r
    count = int(np.count_nonzero(fail))
    fraction = count / n
    score = _region_ssim(a, b, r, differs, (rows.start, cols.start), stats)
    return Comparison(score, fraction, count, n, fail, region)


# rows filtered at once: a band's float64 planes stay near 32 MB (15 planes of 8 bytes), so a
# 4096x4096 comparison fits in a worker's 4 GB; at 256x256 one band holds every row
_BAND_VALUES = 1 << 22


def _region_ssim(a, b, r, differs, origin, stats) -> float:
    """Mean SSIM over the crop's region ``r``, filtering only near the pixels that differ.

    SSIM is 1 wherever the whole window holds identical pixels (equal moments make
    numerator and denominator equal), so only the pixels within a window radius of a
    differing one are computed; their windows read a second radius of real context, so
    no value depends on where the filtered sub-crop ends. ``origin`` is the crop's corner
    in the full frame, where ``stats`` were filtered. Large crops go in bands of rows, each
    filtered with a window radius of real rows around it, so the values are the same.
    """
    sr, sc = _bbox(differs, 2 * _SSIM_PAD)  # what is filtered
    ir, ic = _bbox(differs, _SSIM_PAD)  # what is kept: window radius of a difference
    inside = r[ir, ic]
    total = int(np.count_nonzero(r))
    kept = int(np.count_nonzero(inside))
    band = max(32, _BAND_VALUES // (15 * (sc.stop - sc.start)))
    kept_sum = sum(_band_sum(a, b, k0, min(k0 + band, ir.stop), sr, sc, ir, ic, inside, origin, stats)
                   for k0 in range(ir.start, ir.stop, band))
    kept_sum *= 4.0 / 3.0  # three channels, each four times what _ssim_halves gives
    return float(np.clip((kept_sum + (total - kept)) / total, -1.0, 1.0))


def _band_sum(a, b, k0, k1, sr, sc, ir, ic, inside, origin, stats) -> float:
    """The sum of _ssim_halves over the region's kept pixels in rows [k0, k1) of the crop."""
    f0, f1 = max(k0 - _SSIM_PAD, sr.start), min(k1 + _SSIM_PAD, sr.stop)  # the rows it reads
    x, y = a[f0:f1, sc], b[f0:f1, sc]
    keep_r, keep_c = slice(k0 - f0, k1 - f0), slice(ic.start - sc.start, ic.stop - sc.start)
    c1, c2 = _ssim_constants(1.0)
    if stats is None:
        m = _moments(x, y, "x xx xy y yy")[keep_r, :, keep_c]
        mx, xx, xy, my, yy = (m[:, k:k + 3] for k in range(0, 15, 3))
        my2_c1, vy_c2 = _reference_terms(my, yy, c1, c2)
    else:
        m = _moments(x, y, "x xx xy")[keep_r, :, keep_c]
        mx, xx, xy = (m[:, k:k + 3] for k in range(0, 9, 3))
        fr, fc = slice(origin[0] + k0, origin[0] + k1), slice(origin[1] + ic.start, origin[1] + ic.stop)
        my, my2_c1, vy_c2 = stats.mean[fr, :, fc], stats.mean_squared_c1[fr, :, fc], stats.variance_c2[fr, :, fc]
    q = _ssim_halves(mx, xx, xy, my, my2_c1, vy_c2, c1, c2)
    return float(np.sum(q, where=inside[k0 - ir.start:k1 - ir.start, None, :]))
