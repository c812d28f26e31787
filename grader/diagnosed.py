"""What the diagnosis says about a failing scene, as data (grader/diagnosis.py, grader/appearance.py).

:class:`Hint`: the known mistake (or the starter template) the render clearly matches. :class:`Shown`: where
no known mistake matches, one thing the render shows against the reference, measured per region (the scene
result's ``shows``). Both are re-exported by grader/result.py, whose scene result holds them; their words are
built here and nowhere else.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

NO_MATCH = "No known mistake matches this render"


@dataclass(frozen=True)
class Hint:
    """The known mistake (or the starter template) a failing render clearly matches (grader/diagnosis.py)."""

    kind: str  # mistake | template
    case: str
    text: str  # "looks like ..."
    matched_fraction: float  # of the student's pixels, against the matched render
    next_best_fraction: float  # against the reference or any other candidate

    @property
    def sentence(self) -> str:
        return f"Hint: the render {self.text.rstrip('.')}."

    def to_json(self) -> dict[str, Any]:
        return {"kind": self.kind, "case": self.case, "text": self.text, "sentence": self.sentence,
                "matched_fraction": self.matched_fraction, "next_best_fraction": self.next_best_fraction}

    @classmethod
    def from_json(cls, d: dict[str, Any] | None) -> "Hint | None":
        if not d:
            return None
        return cls(d.get("kind", "mistake"), d.get("case", ""), d.get("text", ""), d.get("matched_fraction", 0.0),
                   d.get("next_best_fraction", 0.0))


SHOWN_KINDS = ("too_bright", "too_dark", "wrong_hue", "too_large", "too_small", "moved")
SHOWN_REGIONS = ("diffuse", "highlight", "ambient")
# what each region is called in a sentence: the words a student sees on the render, not the term's name
_REGION_WORDS = {"diffuse": "the lit area", "highlight": "the highlight", "ambient": "the unlit side"}


@dataclass(frozen=True)
class Shown:
    """One thing a failing render shows against the reference, measured in one region of the reference
    (grader/appearance.py; docs/accuracy.md, "What the render shows").

    ``value`` and ``reference`` are the render's and the reference's numbers, by kind: too_bright and
    too_dark the mean luminance over the region (0-1; for the highlight, its peak above the base colour),
    wrong_hue the chromaticity distance of the mean colours (``reference`` 0; the colours themselves in
    ``colour`` and ``reference_colour``), too_large and too_small the highlight spot's area in pixels,
    moved the shift of its centre in pixels and the reference spot's radius."""

    kind: str  # SHOWN_KINDS
    region: str  # SHOWN_REGIONS
    value: float
    reference: float
    colour: tuple | None = None  # wrong_hue: the render's mean colour (RGB 0-1) in the region ...
    reference_colour: tuple | None = None  # ... and the reference's

    @property
    def words(self) -> str:
        """The clause a sentence is built from: "the lit area is too bright (+35 % luminance)"."""
        where = _REGION_WORDS[self.region]
        if self.kind in ("too_bright", "too_dark"):
            word = "bright" if self.kind == "too_bright" else "dark"
            change = f"{100 * (self.value - self.reference) / self.reference:+.0f} %" if self.reference else \
                f"{self.value:.2f} against 0"
            return f"{where} is too {word} ({change} luminance{' at its peak' if self.region == 'highlight' else ''})"
        if self.kind == "wrong_hue":
            def rgb(c):
                return "(" + ", ".join(f"{x:.2f}" for x in c) + ")" if c else "?"
            return f"{where} has the wrong hue (about {rgb(self.colour)} where the reference has {rgb(self.reference_colour)})"
        if self.kind == "too_large":
            return f"{where} is too large ({self.value / max(self.reference, 1.0):.1f} times the reference's area)"
        if self.kind == "too_small":
            return f"{where} is too small ({100 * self.value / max(self.reference, 1.0):.0f} % of the reference's area)"
        return f"{where} is moved ({self.value:.0f} px from the reference's)"

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"kind": self.kind, "region": self.region, "value": self.value,
                             "reference": self.reference}
        if self.colour is not None:
            d.update(colour=list(self.colour), reference_colour=list(self.reference_colour or ()))
        return d

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "Shown":
        """ValueError for an entry that is not one (an unknown kind or region, a number that is not)."""
        if not isinstance(d, dict) or d.get("kind") not in SHOWN_KINDS or d.get("region") not in SHOWN_REGIONS:
            raise ValueError(f"not a measured appearance: {d!r}")
        colour, ref = d.get("colour"), d.get("reference_colour")
        return cls(d["kind"], d["region"], float(d["value"]), float(d["reference"]),
                   None if colour is None else tuple(float(c) for c in colour),
                   None if ref is None else tuple(float(c) for c in ref))


def shows_sentence(shows: Sequence[Shown]) -> str:
    """The sentence a failing scene with no hint gets before its description: that no known mistake matches,
    and what the render shows ("No known mistake matches this render; it shows: the lit area is too dark
    (-40 % luminance)."), or only the first part where nothing was measured with confidence."""
    if not shows:
        return NO_MATCH + "."
    return f"{NO_MATCH}; it shows: {'; '.join(s.words for s in shows)}."


def shows_from_json(items: Any) -> list[Shown] | None:
    """A document's ``shows`` (None: absent); an entry that is not one (hand-edited, another version) is left out."""
    if items is None:
        return None
    out = []
    for d in items if isinstance(items, list) else []:
        try:
            out.append(Shown.from_json(d))
        except (KeyError, TypeError, ValueError):
            continue
    return out
