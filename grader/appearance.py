"""What a failing render shows, measured against the reference per region: the scene's ``shows``.

When no known mistake matches a render (grader/diagnosis.py), the student still deserves to be told
what is wrong with the picture, in terms of the picture: the lit area too bright or too dark, the
wrong hue, a highlight too large, too small or moved. This module measures it from the render, the
reference and the reference's region map (grader/oracle/regions.py: per pixel ambient, diffuse or
highlight, and the base colour a + d the reference would have without its specular term), stored by
``grader calibrate --write-mistakes`` beside the known-mistake renders. Every threshold below was
measured on the mistake corpus (docs/accuracy.md, "What the render shows"); where a measurement would
be uncertain (too few pixels, the pixels disagreeing among themselves, the base changed so the
highlight cannot be told from it) nothing is said.

Pure numpy on 8-bit codes as floats in [0, 1]: no GL, no files. The result is data
(:class:`grader.result.Shown`); its words are built in grader/result.py.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .diagnosed import Shown

LUMA = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709 luminance of an RGB code triple
NONE, AMBIENT, DIFFUSE, HIGHLIGHT = 0, 1, 2, 3
REGION_CODES = {NONE: 0, AMBIENT: 85, DIFFUSE: 170, HIGHLIGHT: 255}  # the stored map's alpha
REGION_NAMES = {AMBIENT: "ambient", DIFFUSE: "diffuse", HIGHLIGHT: "highlight"}

# --- thresholds (docs/accuracy.md, "What the render shows", has the corpus figures behind each)
MIN_PIXELS = 64  # a region measured needs at least this many pixels covered in both renders ...
MIN_SHARE = 0.02  # ... and this share of the pixels covered in both
STEP = 4.0 / 255.0  # one pixel counts as brighter or darker when its luminance differs by more (the gate's 3 codes)
MIN_CHANGE = 8.0 / 255.0  # a region's mean luminance must move at least this much to be too bright or too dark ...
MIN_RELATIVE = 0.10  # ... and at least this fraction of the reference's
MAJORITY = 0.8  # ... with this share of the region's pixels moving the same way
HUE_MIN = 0.04  # chromaticity distance (L1 of rgb / (r + g + b)) of the region's mean colours for a wrong hue ...
HUE_LUMA = 0.08  # ... both means at least this bright (chromaticity is noise in the dark)
BASE_AGREES = 0.95  # the highlight is measured only where this share of the specular-free pixels agree
SPEC_FREE = 1.0 / 255.0  # a reference pixel within this of its base colour's luminance shows no highlight
MIN_FREE = 200  # specular-free pixels needed to judge the base
PEAK_MIN = 24.0 / 255.0  # a highlight measured must rise this far above its base at its peak
MIN_SPOT = 12  # pixels in the reference's highlight spot (above half its peak)
SIZE = 1.6  # the spot's area this many times larger (or smaller) than the reference's
MOVED_OVERLAP = 0.5  # moved: at most this share of the smaller spot overlaps the other ...
MOVED_RADII = 0.75  # ... and the centroids at least this many of the reference spot's radii apart
PEAK_PERCENTILE = 99.5  # a spot's peak: this percentile of its rise above the base (one hot pixel is no peak)


@dataclass(frozen=True)
class RegionMap:
    """A render's stored map, decoded: the region of each pixel and the reference's base colour a + d."""

    region: np.ndarray  # (h, w) int: NONE, AMBIENT, DIFFUSE, HIGHLIGHT
    base: np.ndarray  # (h, w, 3) float in [0, 1]

    @classmethod
    def from_rgba(cls, rgba: np.ndarray) -> "RegionMap":
        rgba = np.asarray(rgba)
        region = np.round(rgba[..., 3].astype(np.float64) / 85.0).astype(np.int64)
        return cls(region, rgba[..., :3].astype(np.float64) / 255.0)


def _chroma(colour: np.ndarray) -> np.ndarray:
    total = float(np.sum(colour))
    return colour / total if total > 0 else np.full(3, 1.0 / 3.0)


def _rgb(x: np.ndarray) -> tuple:
    return tuple(round(float(c), 3) for c in x)


def _unexplained(student: np.ndarray, reference: np.ndarray, ambient: np.ndarray | None) -> float:
    """The chromaticity distance of the ``student``'s mean colour from the closest colour that a change of
    brightness alone gives: alpha * ambient + beta * (reference - ambient), alpha, beta >= 0, where the
    ambient colour is known (the diffuse region: halving Kd keeps the ambient term, so the mean colour's hue
    moves towards the ambient's without any colour being wrong), else beta * reference."""
    parts = [reference] if ambient is None else [ambient, reference - ambient]
    best = float(np.abs(_chroma(student) - _chroma(reference)).sum())
    basis = np.stack(parts, axis=1)  # (3, k)
    fits = [np.linalg.lstsq(basis, student, rcond=None)[0]] + [np.eye(len(parts))[i] * float(
        student @ parts[i] / max(float(parts[i] @ parts[i]), 1e-12)) for i in range(len(parts))]
    for w in fits:
        if np.all(w >= 0) and float(np.sum(basis @ w)) > 0:
            best = min(best, float(np.abs(_chroma(student) - _chroma(basis @ w)).sum()))
    return best


def stats(image: np.ndarray, coverage: np.ndarray, reference: np.ndarray, reference_coverage: np.ndarray,
          regions: RegionMap) -> dict:
    """The raw measurements behind :func:`measure` (what the thresholds were measured on)."""
    image = np.asarray(image, np.float64)
    reference = np.asarray(reference, np.float64)
    both = np.asarray(coverage, bool) & np.asarray(reference_coverage, bool)
    ys, yr, yb = image @ LUMA, reference @ LUMA, regions.base @ LUMA
    covered = int(both.sum())
    out: dict = {"covered": covered, "regions": {}}
    unlit = both & (regions.region == AMBIENT)  # there the base colour is the ambient term alone
    ambient = regions.base[unlit].mean(axis=0) if int(unlit.sum()) >= MIN_PIXELS else None
    for code, name in REGION_NAMES.items():
        m = both & (regions.region == code)
        n = int(m.sum())
        entry: dict = {"pixels": n}
        if n:
            d = ys[m] - yr[m]
            cs, cr = image[m].mean(axis=0), reference[m].mean(axis=0)
            entry.update(student=float(ys[m].mean()), reference=float(yr[m].mean()),
                         brighter=float(np.mean(d > STEP)), darker=float(np.mean(d < -STEP)),
                         colour=_rgb(cs), reference_colour=_rgb(cr),
                         hue=float(np.abs(_chroma(cs) - _chroma(cr)).sum()),
                         unexplained=_unexplained(cs, cr, ambient if name == "diffuse" else None),
                         ambient_known=ambient is not None)
        out["regions"][name] = entry
    free = both & (np.abs(yr - yb) <= SPEC_FREE) & (regions.region != HIGHLIGHT)
    out["free"] = int(free.sum())
    out["base_agrees"] = float(np.mean(np.abs(ys[free] - yr[free]) <= STEP)) if out["free"] else 0.0
    rise_s, rise_r = np.where(both, ys - yb, 0.0), np.where(both, yr - yb, 0.0)
    peak_r = float(np.percentile(rise_r[both], PEAK_PERCENTILE)) if covered else 0.0
    peak_s = float(np.percentile(rise_s[both], PEAK_PERCENTILE)) if covered else 0.0
    spot_r = both & (rise_r >= peak_r / 2.0) if peak_r > 0 else np.zeros_like(both)
    spot_s = both & (rise_s >= peak_s / 2.0) if peak_s > 0 else np.zeros_like(both)
    hl: dict = {"peak": peak_s, "reference_peak": peak_r, "area": int(spot_s.sum()), "reference_area": int(spot_r.sum())}
    if hl["area"] and hl["reference_area"]:
        rows, cols = np.indices(both.shape)
        cs_ = np.array([rows[spot_s].mean(), cols[spot_s].mean()])
        cr_ = np.array([rows[spot_r].mean(), cols[spot_r].mean()])
        hl["shift"] = float(np.hypot(*(cs_ - cr_)))
        hl["radius"] = float(np.sqrt(hl["reference_area"] / np.pi))
        hl["overlap"] = float((spot_s & spot_r).sum() / min(hl["area"], hl["reference_area"]))
        spec_s = (image[spot_s] - regions.base[spot_s]).mean(axis=0)
        spec_r = (reference[spot_r] - regions.base[spot_r]).mean(axis=0)
        hl.update(colour=_rgb(spec_s), reference_colour=_rgb(spec_r),
                  hue=float(np.abs(_chroma(np.maximum(spec_s, 0)) - _chroma(np.maximum(spec_r, 0))).sum()),
                  luma=float(spec_s @ LUMA), reference_luma=float(spec_r @ LUMA))
    out["highlight"] = hl
    return out


def _measured(entry: dict, covered: int) -> bool:
    return entry.get("pixels", 0) >= max(MIN_PIXELS, MIN_SHARE * covered)


def describe(s: dict) -> list[Shown]:
    """What :func:`stats` says with confidence, as :class:`grader.result.Shown` items (possibly none)."""
    out: list[Shown] = []
    for name in ("diffuse", "ambient"):
        e = s["regions"][name]
        if not _measured(e, s["covered"]):
            continue
        change = e["student"] - e["reference"]
        big = abs(change) >= max(MIN_CHANGE, MIN_RELATIVE * e["reference"])
        if big and change > 0 and e["brighter"] >= MAJORITY:
            out.append(Shown("too_bright", name, round(e["student"], 4), round(e["reference"], 4)))
        elif big and change < 0 and e["darker"] >= MAJORITY:
            out.append(Shown("too_dark", name, round(e["student"], 4), round(e["reference"], 4)))
        # a lit area whose brightness moved while the ambient colour is unknown (hardly any unlit pixel):
        # the hue may have moved only because the ambient term weighs more, so nothing is said of it
        unsure = name == "diffuse" and not e["ambient_known"] and bool(out) and out[-1].region == name
        if not unsure and min(e["student"], e["reference"]) >= HUE_LUMA and min(e["hue"], e["unexplained"]) >= HUE_MIN:
            out.append(Shown("wrong_hue", name, round(e["hue"], 4), 0.0, e["colour"], e["reference_colour"]))
    hl = s["highlight"]
    if s["free"] < MIN_FREE or s["base_agrees"] < BASE_AGREES or any(x.region == "diffuse" for x in out):
        return out  # the base changed: a highlight cannot be told from it
    if hl["reference_peak"] < PEAK_MIN or hl["reference_area"] < MIN_SPOT:
        return out  # the reference shows no highlight to compare with
    if hl["peak"] < hl["reference_peak"] / 4.0:  # no spot at all: too dark, of size unknown
        out.append(Shown("too_dark", "highlight", round(hl["peak"], 4), round(hl["reference_peak"], 4)))
        return out
    if "shift" not in hl:
        return out
    if hl["overlap"] <= MOVED_OVERLAP and hl["shift"] >= MOVED_RADII * hl["radius"]:
        out.append(Shown("moved", "highlight", round(hl["shift"], 1), round(hl["radius"], 1)))
    elif hl["area"] >= SIZE * hl["reference_area"]:
        out.append(Shown("too_large", "highlight", float(hl["area"]), float(hl["reference_area"])))
    elif hl["area"] * SIZE <= hl["reference_area"]:
        out.append(Shown("too_small", "highlight", float(hl["area"]), float(hl["reference_area"])))
    change = hl["peak"] - hl["reference_peak"]
    if abs(change) >= max(MIN_CHANGE, MIN_RELATIVE * hl["reference_peak"]):
        out.append(Shown("too_bright" if change > 0 else "too_dark", "highlight", round(hl["peak"], 4),
                         round(hl["reference_peak"], 4)))
    if min(hl["luma"], hl["reference_luma"]) >= HUE_LUMA and hl["hue"] >= HUE_MIN:
        out.append(Shown("wrong_hue", "highlight", round(hl["hue"], 4), 0.0, hl["colour"], hl["reference_colour"]))
    return out


def measure(image, coverage, reference, reference_coverage, regions: RegionMap) -> list[Shown]:
    """What the render shows against the reference, per region (possibly nothing)."""
    return describe(stats(image, coverage, reference, reference_coverage, regions))
