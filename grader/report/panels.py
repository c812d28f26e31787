"""The report's pictures, computed from a scene's :class:`grader.grading.SceneImages` (pure numpy).

Four panels of the same size per scene: the student's render and the reference as the
grader compared them (8-bit), the difference as a heat map, and the gate's verdict per
pixel. The heat map's scale is logarithmic in 1/255 units: its nine colour stops sit at
0, 1, 3, 7, 15, 31, 63, 127 and 255 (d = 2^k - 1), so a 1-LSB rounding difference is
already visibly distinct from 0 while a wrong highlight (tens of LSBs) stands out. The
colours are matplotlib's "inferno" at those stops (perceptually uniform, readable in
greyscale and by most colour-blind readers; van der Walt & Smith 2015).
"""

from __future__ import annotations

import numpy as np

from ..images import to_u8

# inferno(k / 8), k = 0..8, sampled from matplotlib 3.x and rounded to 8 bits
HEAT_STOPS = np.array([[0, 0, 4], [33, 12, 74], [87, 16, 110], [138, 34, 106], [188, 55, 84],
                       [228, 90, 49], [249, 142, 9], [249, 203, 53], [252, 255, 164]], np.float64)
HEAT_TICKS = (0, 1, 3, 7, 15, 31, 63, 127, 255)  # difference in 1/255 at each stop
BACKGROUND = (112, 112, 112)  # outside both objects: neutral grey, not a colour of the scale
FAILING = (255, 0, 255)  # magenta: the tolerance gate rejected the pixel
NONFINITE = (0, 230, 64)  # green: NaN or Inf in the student's float output (no heat-map colour is green)


def difference_units(image: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Per pixel, the largest channel difference at the same pixel, in 1/255 units (int, 0..255)."""
    return _units(to_u8(image), to_u8(reference))


def _units(image_u8: np.ndarray, reference_u8: np.ndarray) -> np.ndarray:
    d = np.abs(image_u8.astype(np.int16) - reference_u8.astype(np.int16))
    return np.maximum(np.maximum(d[..., 0], d[..., 1]), d[..., 2])  # several times quicker than .max(axis=2)


def heat_colour(units: np.ndarray) -> np.ndarray:
    """Map differences in 1/255 units to RGB uint8: linear between the stops at 2^k - 1."""
    t = np.log2(1.0 + np.clip(np.asarray(units, np.float64), 0, 255))  # 0..8, the stop index
    k = np.minimum(np.floor(t).astype(int), 7)
    f = (t - k)[..., None]
    return np.round(HEAT_STOPS[k] * (1.0 - f) + HEAT_STOPS[k + 1] * f).astype(np.uint8)


# heat_colour of every difference 0..255, then the background's and NaN's colours (entries 256, 257): the
# heat map is one lookup (the same bytes as heat_colour and two masked writes, in a fraction of the time)
HEAT_TABLE = heat_colour(np.arange(256))
_HEAT_LOOKUP = np.vstack([HEAT_TABLE, np.array([BACKGROUND, NONFINITE], np.uint8)])


def codes(image: np.ndarray) -> np.ndarray:
    """The 8-bit codes of an image the grader quantised (grader.compare.quantize: k/255 in float32), as
    :func:`grader.images.to_u8` gives them for such an image, without its float64 copy and its nan_to_num
    (about 3x quicker at 256x256). NaN is 0, as there."""
    q = np.fmax(np.asarray(image, np.float32), np.float32(0.0))  # fmax: NaN -> 0
    np.fmin(q, np.float32(1.0), out=q)
    q *= np.float32(255.0)
    np.rint(q, out=q)
    return q.astype(np.uint8)


def heat_map(image, reference, coverage, reference_coverage, nonfinite) -> tuple[np.ndarray, int]:
    """(RGB uint8 heat map, largest difference in 1/255 over the objects)."""
    return _heat(to_u8(image), to_u8(reference), coverage, reference_coverage, nonfinite)


def _heat(image_u8, reference_u8, coverage, reference_coverage, nonfinite) -> tuple[np.ndarray, int]:
    units = _units(image_u8, reference_u8)
    objects = np.logical_or(coverage, reference_coverage)
    largest = int(units[objects].max()) if objects.any() else 0
    units[~objects] = 256
    units[nonfinite] = 257
    return _HEAT_LOOKUP[units], largest


def gate_panel(image, failing, nonfinite) -> np.ndarray:
    """The student's render dimmed to grey, rejected pixels magenta, NaN/Inf green on top."""
    return _gate(to_u8(image), failing, nonfinite)


def _gate(image_u8, failing, nonfinite) -> np.ndarray:
    grey = image_u8.astype(np.float64) @ np.array([0.299, 0.587, 0.114])  # Rec. 601 luma
    base = np.round(40.0 + 0.45 * grey).astype(np.uint8)  # dim: marks must outshine any render
    out = np.repeat(base[..., None], 3, axis=2)
    out[failing] = FAILING
    out[nonfinite] = NONFINITE
    return out


KINDS = ("student", "reference", "difference", "gate")


def scene_panels(images, kinds=KINDS, u8=None) -> dict:
    """name -> RGB uint8 array for one scene's SceneImages (only the ``kinds`` asked for), plus the
    largest difference when the heat map is among them. ``u8``: the render and the reference as
    :func:`grader.images.to_u8` gives them, where the caller has them already."""
    student, reference = u8 if u8 is not None else (codes(images.image), codes(images.reference))
    out: dict = {}
    if "student" in kinds:
        out["student"] = student
    if "reference" in kinds:
        out["reference"] = reference
    if "difference" in kinds:
        out["difference"], out["largest"] = _heat(student, reference, images.coverage, images.reference_coverage,
                                                  images.nonfinite)
    if "gate" in kinds:
        out["gate"] = _gate(student, images.failing, images.nonfinite)
    return out


def css_rgb(c) -> str:
    return "rgb({},{},{})".format(*(int(x) for x in c))
