"""The optional top-level ``design:`` key of an assignment: where ``grader design`` may search.

Checked whenever the assignment file is read (grader/course/parse.py), so a typo fails every verb
with its file and line, not only ``grader design``; what the search does with the ranges is
grader/design/ranges.py's (docs/assignments.md, "Designing scenes").
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from .assets import read_mesh
from .yamlcheck import Checker, load_yaml, mapping, text, vec

DESIGN_KEYS = {"meshes", "fov_y", "framing", "light_kinds", "light_distance", "direction_length", "scale",
               "material", "lights", "search_resolution", "light_directions"}
KINDS = ("directional", "point")
OUTSIDE = 1.05  # never closer than this (radii): outside the bounding sphere, so never inside the object


def _pair(lo=-math.inf, hi=math.inf):
    def read(c, v, where, line):
        a, b = vec((2,), lo, hi)(c, v, where, line)
        if a > b:
            c.fail(where, line, f"expected [low, high] with low <= high, got {v!r}")
        return (a, b)
    return read


def read_design(c, v, line, base) -> dict:
    """The ``design:`` key, checked (SceneError naming file:line); {name: value} of what it gives."""
    mapping(c, v, "design", line)
    c.no_unknown(v, DESIGN_KEYS, "design")
    out: dict[str, Any] = {}
    if "meshes" in v:
        meshes = v["meshes"]
        if not isinstance(meshes, list) or not meshes:
            c.fail("design.meshes", c.line_of(v, "meshes"), "expected a non-empty list of meshes (as a scene's mesh:)")
        out["meshes"] = tuple((m, read_mesh(c, m, f"design.meshes[{i}]", c.line_of(v, "meshes"), base))
                              for i, m in enumerate(meshes))
    for key, lo, hi in (("fov_y", 1, 170), ("framing", 0.01, 10), ("light_distance", OUTSIDE, 1e4),
                        ("direction_length", 1e-3, 1e3), ("scale", 1e-3, 1e3)):
        if key in v:
            out[key] = c.get(v, key, "design", _pair(lo, hi))
    if "light_kinds" in v:
        kinds = v["light_kinds"]
        if not isinstance(kinds, list) or not kinds or any(k not in KINDS for k in kinds):
            c.fail("design.light_kinds", c.line_of(v, "light_kinds"), f"expected a list of {' and '.join(KINDS)}")
        out["light_kinds"] = tuple(dict.fromkeys(kinds))
    for key in ("material", "lights"):
        if key in v:
            fields = c.get(v, key, "design", mapping)
            out[key] = {text(c, name, f"design.{key}", c.line_of(fields, name)):
                        c.get(fields, name, f"design.{key}", _pair(0, 1e6)) for name in fields}
    if "light_directions" in v:  # which of the scenes' light fields are directions (parse.py checks they are fields)
        fields = v["light_directions"]
        if not isinstance(fields, list) or not fields or any(
                not isinstance(f, str) or not f.isidentifier() or f in ("position", "Ia", "Id", "Is") for f in fields):
            c.fail("design.light_directions", c.line_of(v, "light_directions"),
                   "expected a list of light field names that hold a direction, e.g. [spot_direction]")
        out["light_directions"] = tuple(dict.fromkeys(fields))
    if "search_resolution" in v:
        w, h = c.get(v, "search_resolution", "design", vec((2,), 16, 1024))
        out["search_resolution"] = (int(w), int(h))
    return out


def design_of(path: Path, doc=None) -> dict:
    """What the ``design:`` key of the assignment file ``path`` gives ({} without one); ``doc``: the file
    as grader/course/yamlcheck.py's ``load_yaml`` read it, when the caller has it already."""
    path = Path(path)
    doc = load_yaml(path) if doc is None else doc
    if not isinstance(doc, dict) or "design" not in doc:
        return {}
    c = Checker(path)
    return read_design(c, doc["design"], c.line_of(doc, "design"), path.parent)
