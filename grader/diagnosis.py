"""Tell the student which known mistake a failing render looks like, when one clearly matches.

``grader calibrate --write-mistakes`` stores, for every mistake of the corpus that has a
hint, its render in each scene it fails (``reference/mistakes/<assignment>/<case>/<scene>.png``,
RGBA like the references) and a manifest with the hint and the scene's render hash. The
grader never reads tests/: a worker loads a scene's part of this store when the scene first fails, and keeps it.

The rule (docs/accuracy.md, "Diagnosis"): with f(x) the tolerance gate's failing fraction
of the student's render against image x under the scene's own thresholds, and e the
scene's ``max_failing_fraction``, the best-matching mistake m1 is named only if

    3 * (f(m1) + e) <= f(m2) + e      (m2: the next best mistake)   and
    3 * (f(m1) + e) <= f(ref) + e

i.e. it matches at least three times better than any other candidate, counting a
failing fraction within the pass limit as no better than the limit itself. So two
mistakes that look alike in a scene are never told apart by noise, and a render that
is simply different from everything (several mistakes at once, something new) gets no
hint. Mistakes that share a hint count as one candidate. A stale entry (the scene changed since the store was built) is never used.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import compare as cmp
from .course import MANIFEST
from .result import Hint

FACTOR = 3.0  # how much better the named mistake must match than every other candidate


TEMPLATE = "template"  # the manifest entry of an assignment's starter template (kind "template")


@dataclass(frozen=True)
class Match:
    case: str
    hint: str
    fraction: float  # failing fraction against the mistake's render
    runner_up: float  # the next best candidate's (another mistake or the reference)
    kind: str = "mistake"  # or "template": the render is still the starter template's


def gate_fraction(image, coverage, other, other_coverage, thresholds) -> float:
    """The tolerance gate's failing fraction of ``image`` against ``other``, as compare() computes it."""
    region = cmp.object_region(coverage, other_coverage)
    n = int(region.sum())
    if n == 0:
        return 0.0
    rows, cols = cmp._bbox(region, thresholds.shift_radius)
    fail = cmp.failing_codes(cmp._codes(image[rows, cols]), cmp._codes(other[rows, cols]),
                             shift_radius=thresholds.shift_radius,
                             tolerance=int(thresholds.tolerance)) & region[rows, cols]
    return int(fail.sum()) / n


def choose(fractions: dict, reference_fraction: float, limit: float) -> tuple[str, float] | None:
    """The rule above on {candidate: fraction}: (candidate, runner-up fraction) of the clearly best, or None."""
    if not fractions:
        return None
    ranked = sorted(fractions.items(), key=lambda kv: kv[1])
    best, f1 = ranked[0]
    runner_up = min([reference_fraction] + [f for _, f in ranked[1:]])
    if FACTOR * (f1 + limit) <= runner_up + limit:
        return best, runner_up
    return None


@dataclass
class _Prepared:
    """An 8-bit render with its gate bounds (compare.gate_bounds) and its coverage dilated like
    compare.object_region's: what every comparison with it needs, computed once.

    Planes laid out (3, h, w), and the upper bound kept as the span ``high - low``: a code c
    lies outside [low, high] exactly when the uint8 difference c - low (wrapping below low)
    exceeds the span, one subtraction and one comparison over contiguous rows. Measured on a
    blinn_phong render failing every scene (16 candidates a scene): the matching went from
    165 to 50 ms, 0.55 to 0.16 ms per one-way check (docs/accuracy.md, "Diagnosis")."""

    codes: np.ndarray  # uint8 (3, h, w)
    low: np.ndarray  # uint8 (3, h, w)
    span: np.ndarray  # uint8 (3, h, w): high - low
    region: np.ndarray  # bool (h, w)


def prepare_codes(codes: np.ndarray, coverage: np.ndarray, thresholds) -> _Prepared:
    low, high = cmp.gate_bounds(codes, thresholds.shift_radius, int(thresholds.tolerance))

    def planar(x):
        return np.ascontiguousarray(np.moveaxis(x, 2, 0))

    return _Prepared(planar(codes), planar(low), planar(high - low), cmp.object_region(coverage, coverage))


def prepare(image: np.ndarray, coverage: np.ndarray, thresholds) -> _Prepared:
    """:func:`prepare_codes` of a quantised float image."""
    return prepare_codes(cmp._codes(image), coverage, thresholds)


def _outside(codes, low, span) -> np.ndarray:
    """(h, w) bool: where any channel of ``codes`` lies outside [low, low + span] (planar uint8)."""
    out = np.subtract(codes, low) > span  # below low wraps to at least 256 - low + codes > span
    return out[0] | out[1] | out[2]


def prepared_fraction(a: _Prepared, b: _Prepared) -> float:
    """gate_fraction() of two prepared renders: compare()'s own integer gate, bounds precomputed."""
    region = a.region | b.region
    n = int(np.count_nonzero(region))
    if n == 0:
        return 0.0
    rows, cols = cmp._bbox(region, 0)
    box = (slice(None), rows, cols)
    fail = _outside(a.codes[box], b.low[box], b.span[box]) | _outside(b.codes[box], a.low[box], a.span[box])
    return int(np.count_nonzero(fail & region[rows, cols])) / n


class MistakeStore:
    """The stored mistake renders; ``match(scene, image, coverage, ref_fraction)`` -> Match or None."""

    def __init__(self, root: Path):
        """``root``: the course's reference/mistakes/ (grader.course.Course.mistakes_dir)."""
        self.root = Path(root)
        self._manifest: dict | None = None
        self._scenes: dict = {}  # (assignment, scene) -> [(case, hint, _Prepared)]
        self._regions: dict = {}  # (assignment, scene) -> appearance.RegionMap | None
        self.digest = ""  # of the manifest: a cached grade with other hints is not reused

    @property
    def manifest(self) -> dict:
        if self._manifest is None:
            try:
                raw = (self.root / MANIFEST).read_bytes()
                self.digest = hashlib.sha256(raw).hexdigest()
                self._manifest = json.loads(raw)
            except (OSError, ValueError):
                self._manifest = {}  # no store (or a broken one): no hints, grading goes on
        return self._manifest

    def candidates(self, scene) -> list:
        """The usable mistake renders of a scene, loaded and prepared once, on the scene's first
        failure in this worker (stale entries left out): about 16 PNGs and 20 ms per scene, so
        a worker never spends the 1.6 s that all 457 cost on a class of correct shaders."""
        key = (scene.assignment, scene.label)
        if key not in self._scenes:
            from .images import read_reference_codes

            found = []
            cases = self.manifest.get("assignments", {}).get(scene.assignment, {})
            for case, entry in sorted(cases.items()):
                where = entry.get("scenes", {}).get(scene.label)
                if not where or where.get("scene_hash") != scene.render_hash:
                    continue
                try:
                    codes, coverage = read_reference_codes(self.root / where["file"])
                except (OSError, ValueError, KeyError):
                    continue
                if codes.shape[:2] != (scene.resolution[1], scene.resolution[0]):
                    continue
                found.append((case, entry.get("hint", ""), prepare_codes(codes, coverage, scene.thresholds)))
            self._scenes[key] = found
        return self._scenes[key]

    def match(self, scene, image: np.ndarray, coverage: np.ndarray, reference_fraction: float) -> Match | None:
        cands = self.candidates(scene)
        if not cands:
            return None
        student = prepare(image, coverage, scene.thresholds)
        # mistakes that share a hint are one candidate (e.g. r = reflect(l, n) and v = normalize(epos)
        # give the same image in Phong): the closest of them speaks for the group. The starter
        # template is one more candidate: a render still like it is told what is missing, and
        # no mistake is named for it unless the mistake matches three times better
        by_hint: dict = {}
        for case, hint, prepared in cands:
            f = prepared_fraction(student, prepared)
            if hint not in by_hint or f < by_hint[hint][1]:
                by_hint[hint] = (case, f)
        chosen = choose({h: f for h, (_, f) in by_hint.items()}, reference_fraction,
                        scene.thresholds.max_failing_fraction)
        if chosen is None:
            return None
        hint, runner_up = chosen
        case, fraction = by_hint[hint]
        return Match(case, hint, fraction, runner_up, TEMPLATE if case == TEMPLATE else "mistake")

    def regions(self, scene):
        """The scene's region map (grader/appearance.py's ``RegionMap``: ambient, diffuse or highlight per pixel
        of the reference, and its base colour), stored beside the mistake renders under the manifest's
        ``regions`` key; None where none is stored, it is stale (the scene changed) or unreadable."""
        key = (scene.assignment, scene.label)
        if key not in self._regions:
            from .appearance import RegionMap

            found = None
            where = None
            maps = self.manifest.get("regions")
            if isinstance(maps, dict) and isinstance(maps.get(scene.assignment), dict):
                where = maps[scene.assignment].get(scene.label)
            if isinstance(where, dict) and where.get("scene_hash") == scene.render_hash:
                try:
                    from PIL import Image

                    with Image.open(self.root / where["file"]) as im:
                        rgba = np.asarray(im.convert("RGBA"))
                    if rgba.shape[:2] == (scene.resolution[1], scene.resolution[0]):
                        found = RegionMap.from_rgba(rgba)
                except (OSError, ValueError, KeyError, TypeError):
                    found = None
            self._regions[key] = found
        return self._regions[key]

    def shows(self, scene, image, coverage, reference, reference_coverage) -> list:
        """What a render no known mistake matches shows against the reference (grader/appearance.py):
        [grader.result.Shown], empty where the scene has no usable region map or nothing is clear."""
        regions = self.regions(scene)
        if regions is None:
            return []
        from .appearance import measure

        return measure(image, coverage, reference, reference_coverage, regions)

    def template_match(self, assignment: str, sources) -> Match | None:
        """The template's hint when the submitted files are the starter template's, unchanged
        (line endings and trailing blanks aside): every failing scene then gets it, whatever
        its render looks like against the stored ones."""
        entry = self.manifest.get("assignments", {}).get(assignment, {}).get(TEMPLATE)
        if not entry or not entry.get("source_hash") or sources.vertex is None or sources.fragment is None:
            return None
        if source_hash(sources.vertex, sources.fragment) != entry["source_hash"]:
            return None
        return Match(TEMPLATE, entry.get("hint", ""), 0.0, 1.0, TEMPLATE)


def source_hash(vertex: bytes, fragment: bytes) -> str:
    """A shader pair's hash, blind to what an editor or a checkout may change (CRLF, a BOM, trailing blanks)."""
    def normal(data: bytes) -> bytes:
        text = data.decode("utf-8", errors="replace").lstrip("\ufeff").replace("\r\n", "\n").replace("\r", "\n")
        return "\n".join(line.rstrip() for line in text.strip().split("\n")).encode()

    return hashlib.sha256(normal(vertex) + b"\0" + normal(fragment)).hexdigest()


def hint(match: Match) -> Hint:
    """The scene result's :class:`grader.result.Hint`: what was matched and how clearly, as data."""
    return Hint(match.kind, match.case, match.hint.rstrip("."),
                round(match.fraction, 6),  # of the student's pixels, against the matched render
                round(match.runner_up, 6))  # against the reference or any other candidate
