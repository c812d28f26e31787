"""How a GL image agrees with the oracle's render of the same scene: interior pixels strictly, the rest
shift-tolerantly (tests/test_oracle.py; figures in docs/accuracy.md, "Reference oracle")."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .render import OracleFrame

_EIGHT = np.ones((3, 3), bool)


@dataclass(frozen=True)
class Agreement:
    """How a GL image agrees with the oracle's render of the same scene (units: 1/255)."""

    interior_pixels: int
    interior_max_diff: float  # worst channel difference over covered interior pixels
    interior_over: int  # interior pixels beyond the interior tolerance
    edge_pixels: int
    edge_failing: int  # edge pixels the shift-tolerant gate rejects
    coverage_mismatch: int  # pixels covered in one image only

    def passed(self, max_edge_failing_fraction: float = 0.0) -> bool:
        return self.interior_over == 0 and self.edge_failing <= max_edge_failing_fraction * max(self.edge_pixels, 1)


INTERIOR_TOLERANCE = 2.0  # /255: the reference is 8-bit, the oracle exact; rounding alone is 0.5
EDGE_TOLERANCE = 2.0  # /255, with a 1-pixel shift radius


def agreement(image: np.ndarray, coverage: np.ndarray, frame: OracleFrame,
              interior_tolerance: float = INTERIOR_TOLERANCE, edge_tolerance: float = EDGE_TOLERANCE,
              shift_radius: int = 1) -> Agreement:
    """Compare an 8-bit GL image (float in [0, 1]) and its coverage with the oracle's frame.

    Interior pixels (covered in both, coverage eroded by one pixel in both, and not next
    to a jump the oracle found) must be within ``interior_tolerance``; all other pixels
    of the object region are judged by :func:`grader.compare.failing_pixels` with
    ``shift_radius`` (a pixel passes if it lies within the other image's neighbourhood
    range, widened by ``edge_tolerance``), both ways. A pixel only one image covers, next to one
    both cover (a tie on a silhouette: the fill rule is the driver's), is counted in
    ``coverage_mismatch``, not judged by its colour: on a textured surface it may show a texel, or
    a face behind, that no neighbour in the other image shows. Farther from the shared coverage
    (a raster shifted by a whole pixel) it is judged as any other.
    """
    from ..compare import failing_pixels, object_region

    oracle = np.clip(np.nan_to_num(frame.color, nan=0.0), 0.0, 1.0)
    interior = (ndimage.binary_erosion(coverage, _EIGHT) & ndimage.binary_erosion(frame.coverage, _EIGHT)
                & ~frame.edges)
    diff = np.abs(np.asarray(image, np.float64) - oracle).max(axis=2) * 255.0
    region = object_region(coverage, frame.coverage)
    edge = region & ~interior
    fail = failing_pixels(np.asarray(image, np.float64), oracle, shift_radius=shift_radius,
                          tolerance=edge_tolerance / 255.0 + 1e-9) & edge
    tie = (coverage != frame.coverage) & ndimage.binary_dilation(coverage & frame.coverage, _EIGHT)
    fail &= ~tie
    return Agreement(
        interior_pixels=int(interior.sum()),
        interior_max_diff=float(diff[interior].max()) if interior.any() else 0.0,
        interior_over=int((diff[interior] > interior_tolerance + 1e-6).sum()),
        edge_pixels=int(edge.sum()),
        edge_failing=int(fail.sum()),
        coverage_mismatch=int((coverage != frame.coverage).sum()),
    )
