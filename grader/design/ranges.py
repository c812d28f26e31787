"""Where ``grader design`` searches: the ranges of an assignment's scene parameters (pure: no GL).

By default every range comes from the assignment's own scenes: their meshes, their fields of view,
how large the object fills the frame, their light and material values, their non-uniform scales, the
per-scene uniforms they set. Two ranges reach past the scenes on purpose, because what the scenes
never do is what the search is for: lights come from every direction (behind the object included)
and of every kind the assignment can show (grader/coverage.py's ``light_kinds``), and point lights
from 1.25 object radii of the centre (a quarter radius above a sphere's surface) to the farthest the
scenes use (at least 2.5 radii). The optional top-level ``design:`` key of the assignment gives any of
them explicitly (docs/assignments.md, "Designing scenes"); grader/course/design.py checks it when the
file is read, so a typo fails every verb with its line.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from ..course.design import KINDS, OUTSIDE
from ..course.yamlcheck import merge_scene

LIGHT_COLOURS = ("Ia", "Id", "Is")
NEAREST_LIGHT = 1.25  # object radii from its centre: a point light's closest by default
FARTHEST_LIGHT = 2.5  # ... and the farthest it may be at least
DIRECTION_LENGTH = (1.0, 2.0)  # a directional light's xyz is at least this long at both ends: not normalising it shows
SEARCH_SIDE = 96  # pixels along the longer side while searching (docs/performance.md, "grader design")


# --------------------------------------------------------------------------- the object's extent

def extent(positions: np.ndarray, model: np.ndarray) -> tuple[np.ndarray, float]:
    """(centre, bounding radius) of a mesh's positions under a model matrix, world space."""
    p = np.asarray(positions, np.float64) @ model[:3, :3].T + model[:3, 3]
    centre = (p.min(axis=0) + p.max(axis=0)) / 2.0
    return centre, float(np.linalg.norm(p - centre, axis=1).max())


def framing(scene, positions) -> float:
    """How large the object is in the frame: its bounding radius over half the view's height at its centre."""
    centre, radius = extent(positions, scene.model_matrix)
    distance = float(np.linalg.norm(np.subtract(scene.camera.eye, centre)))
    return radius / (distance * math.tan(math.radians(scene.camera.fov_y) / 2.0))


@dataclass
class Ranges:
    """The search space: what a candidate scene may be (derived, then the ``design:`` key's values over them)."""

    meshes: tuple  # ((raw mesh mapping, MeshSpec), ...)
    fov_y: tuple[float, float]
    framing: tuple[float, float]
    light_kinds: tuple
    light_distance: tuple[float, float]  # point lights: distance from the object's centre, in bounding radii
    direction_length: tuple[float, float]  # directional lights: the length of the xyz written
    scale: tuple[float, float] | None  # per axis, for non-uniform scales; None: the templates' own scale only
    material: dict[str, tuple[float, float]]  # field -> (low, high): a number, or every channel of a colour
    lights: dict[str, tuple[float, float]]  # Ia / Id / Is -> (low, high) per channel
    uniforms: dict  # per-scene uniform -> the values the scenes give it
    search_resolution: tuple
    templates: tuple  # (raw scene mapping as written, merged with defaults, Scene) of each still scene
    explicit: tuple = field(default_factory=tuple)  # the names the design: key gave

    def describe(self) -> list[str]:
        """One line per range, for the report and the YAML's header."""
        def rng(p):
            return f"{p[0]:.3g}–{p[1]:.3g}"
        meshes = ", ".join(sorted({spec.describe() for _, spec in self.meshes}))
        lines = [f"meshes: {meshes}", f"fov_y: {rng(self.fov_y)}°",
                 f"framing (object radius / half the view height): {rng(self.framing)}",
                 f"light kinds: {', '.join(self.light_kinds)}, from every direction",
                 f"point lights: {rng(self.light_distance)} object radii from its centre",
                 f"directional lights: xyz {rng(self.direction_length)} long",
                 "scale: " + (f"non-uniform, {rng(self.scale)} per axis, or the scenes' own" if self.scale
                              else "the scenes' own (none is non-uniform)")]
        if self.material:
            lines.append("material: " + ", ".join(f"{k} {rng(v)}" for k, v in sorted(self.material.items())))
        if self.lights:
            lines.append("light colours: " + ", ".join(f"{k} {rng(v)}" for k, v in sorted(self.lights.items())))
        if self.uniforms:
            lines.append("uniforms: " + ", ".join(f"{k} from {sorted(v)}" for k, v in sorted(self.uniforms.items())))
        w, h = self.search_resolution
        lines.append(f"searched at {w}x{h}")
        if self.explicit:
            lines.append(f"given by the assignment's design: key: {', '.join(self.explicit)}")
        return lines


def _merge(base, over):
    """A scene merged with the assignment's defaults, as the parser does (grader/course/yamlcheck.py's
    merge_scene: deeply, but a mesh of another kind replaces the default's, ...), as plain data."""
    return _plain(merge_scene(base, over))


def _plain(v):
    """YAML's loaded data as plain dicts and lists (the line-keeping mapping dropped)."""
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_plain(x) for x in v]
    return v


def _numbers(v) -> list[float] | None:
    if isinstance(v, bool):
        return None
    if isinstance(v, (int, float)):
        return [float(v)]
    if isinstance(v, list) and v and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        return [float(x) for x in v[:3]]
    return None


def derive(assignment, doc: dict, positions_of, light_kinds: dict, explicit: dict | None = None) -> Ranges:
    """The ranges of ``assignment`` (parsed) from its raw YAML ``doc``; ``positions_of(MeshSpec)`` gives a
    mesh's vertex positions; ``light_kinds``: coverage.light_kinds (kind -> why it cannot apply, or None)."""
    explicit = explicit or {}
    defaults = _plain(doc.get("defaults") or {})
    raw_scenes = [_plain(s) for s in doc["scenes"]]
    templates, fovs, frames, scales, distances, lengths = [], [], [], [], [], []
    meshes: dict[str, tuple] = {}  # the mesh as written, as JSON -> (as written, MeshSpec)
    non_uniform = False
    material: dict[str, list[float]] = {}
    lights: dict[str, list[float]] = {}
    uniforms: dict[str, set] = {}
    for raw, scene in zip(raw_scenes, assignment.scenes):
        merged = _merge(defaults, raw)
        if scene.frames:  # an animation is no template: its frames differ from its keys
            continue
        templates.append((raw, merged, scene))
        meshes.setdefault(json.dumps(merged["mesh"], sort_keys=True), (merged["mesh"], scene.mesh))
        positions = positions_of(scene.mesh)
        fovs.append(scene.camera.fov_y)
        frames.append(framing(scene, positions))
        sc = scene.transform.scale
        scales += [abs(x) for x in sc]
        non_uniform |= max(map(abs, sc)) > 1.0001 * min(map(abs, sc))
        centre, radius = extent(positions, scene.model_matrix)
        for li in scene.lights:
            if li.is_directional:
                lengths.append(float(np.linalg.norm(li.position[:3])))
            else:
                distances.append(float(np.linalg.norm(np.subtract(li.position[:3], centre))) / radius)
        for name, value in (merged.get("material") or {}).items():
            nums = _numbers(value)
            if nums:
                material.setdefault(name, []).extend(nums)
        for li in ([merged["light"]] if "light" in merged else merged.get("lights") or []):
            for name in LIGHT_COLOURS:
                nums = _numbers(li.get(name))
                if nums:
                    lights.setdefault(name, []).extend(nums)
        for name, value in (merged.get("uniforms") or {}).items():
            if _numbers(value) and not isinstance(value, list):
                uniforms.setdefault(name, set()).add(value)
    if not templates:
        raise ValueError(f"{assignment.name}: every scene is an animation; grader design starts from a still scene")
    kinds = tuple(k for k in KINDS if light_kinds.get(k) is None)
    near = max(OUTSIDE, min([NEAREST_LIGHT] + distances))
    width, height = templates[0][2].resolution
    side = SEARCH_SIDE / max(width, height)
    ranges = Ranges(
        meshes=tuple(meshes.values()), fov_y=(min(fovs), max(fovs)), framing=(min(frames), max(frames)),
        light_kinds=kinds or tuple(sorted({"directional" if li.is_directional else "point"
                                           for _, _, s in templates for li in s.lights})),
        light_distance=(near, max([FARTHEST_LIGHT] + distances)),
        direction_length=(min([DIRECTION_LENGTH[0]] + lengths), max([DIRECTION_LENGTH[1]] + lengths)),
        scale=(min(scales), max(scales)) if non_uniform else None,
        material={k: (min(v), max(v)) for k, v in material.items()},
        lights={k: (min(v), max(v)) for k, v in lights.items()},
        uniforms={k: tuple(sorted(v)) for k, v in uniforms.items()},
        search_resolution=(max(16, round(width * side)), max(16, round(height * side))),
        templates=tuple(templates))
    for key, value in explicit.items():
        if key in ("material", "lights"):
            getattr(ranges, key).update(value)
        else:
            setattr(ranges, key, value if key != "scale" or value[0] != value[1] else None)
    ranges.explicit = tuple(explicit)
    return ranges
