"""Which lighting configurations a scene shows on its visible pixels (pure: no GL, no files).

A scene can only catch a mistake where the mistake changes the picture: an ``abs()`` in the
specular shows only where n·h < 0 is visible (the light behind the object), a missing clamp of
the diffuse term only on the unlit side, a normal moved by the model-view matrix only under a
non-uniform scale. ``grader calibrate`` therefore measures, per scene, on how many of its visible
pixels each configuration holds, and calls a configuration no scene of an assignment shows a
*hole* (docs/accuracy.md, "Coverage").

Everything is geometry, independent of the GLSL names: the float64 oracle's rasteriser
(:mod:`grader.oracle.raster`) gives the visible triangle and the eye-space position and normal of
every covered pixel, the scene's lights (world space, moved to eye space by the view matrix) give l,
the camera gives v. The one configuration geometry cannot tell, a sum clipped above 1, is the reference
solution's own unclamped output, measured in GL by the caller and passed in (``clipped``).

Two kinds of configuration. The *geometric* ones (the light behind the surface, a grazing view, a close
point light, the light kinds, a non-uniform scale, coarse and fine meshes) mean the same in every model
and are measured for every assignment. The *model-specific* ones are a lighting model's own terms (the
light behind the object is where Blinn-Phong's |n·h|^shininess lights the rim; the clipped sum is the
sum of its terms; the Fresnel rise is Cook-Torrance's): they are measured only where the assignment's
lighting model lists them (``LightingModel.coverage``), and an assignment without a lighting model, or
with one that does not define them, gets "not measured", never a hole.

A scene *shows* a configuration when it holds on at least ``SHOWN_SHARE`` × the scene's
max_failing_fraction of its visible pixels: a mistake that changes only those pixels can then fail
the scene with the same factor to spare, even if every one of them fails.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from .interface import LIGHT_DIRECTIONS, light_direction
from .oracle.raster import clip_near, rasterize, vertex_stage
from .course.model import Scene

# Thresholds (docs/accuracy.md, "Coverage", has the figures behind each).
SHOWN_SHARE = 2.0  # × max_failing_fraction: the share of visible pixels a configuration must hold on
UNLIT_LN = -0.1  # l·n below this: clearly on the unlit side (an unclamped diffuse is off by ≥ 0.1·Kd·Id)
# n·h below −t: where a specular that skips max() (abs(), pow of a negative base) lights the rim, i.e.
# |n·h|^shininess ≥ 4/255, more than the gate's tolerance at a highlight of 1: t = (4/255)^(1/shininess)
# (0.60 at shininess 8, 0.88 at 32, 0.955 at 90); BEHIND_NH where the material gives no shininess
BEHIND_NH = -0.9
BEHIND_VISIBLE = 4.0 / 255.0
GRAZING_NV = 0.1  # n·v below this (84° from the view): a fine sphere has it on only 1.0–1.4 % of its pixels
CLOSE_DISTANCE = 1.0  # × the object's bounding radius: a point light this close to a lit pixel
LIT_LN = 0.1  # l·n above this: the light shows on the pixel
NON_UNIFORM_DEGREES = 3.0  # a normal moved by the model-view instead of its inverse transpose turns this far
COARSE_DEGREES = 20.0  # the visible triangle's vertex normals span at least this: interpolation shows
FINE_DEGREES = 15.0  # ... at most this (and more than FLAT_DEGREES): a smooth surface, finely tessellated
FLAT_DEGREES = 0.5  # less: a flat face (every vertex normal the same), neither coarse nor fine
CLIPPED_ABOVE = 1.0 + 4.0 / 255.0  # the reference's unclamped output: more than the gate's 3 codes above 1
# Schlick's Fresnel rises from F0 towards 1 as (1 − h·v)^5: above this the rise is 10 % of the way to 1 (with a
# dielectric's F0 = 0.04, F ≥ 0.14, 3.5 × F0), so F from n·v, a constant F0 or F0 not mixed by metallic shows
FRESNEL_RISE = 0.1
# geometry is rasterised at this fraction of the scene's resolution: shares are area fractions, and over the
# 66 shipped scenes they move by at most 0.5 points at half the size, for a quarter of the time (1.4 against 5.3 s)
RESOLUTION_SCALE = 0.5
MIN_SIDE = 32


@dataclass(frozen=True)
class Configuration:
    name: str  # JSON key
    label: str  # printed (never the name: a course may call a scene light_behind)
    geometric: bool = True  # False: a lighting model's own term, measured where its model lists it


CONFIGURATIONS = (
    Configuration("unlit_side", "light behind the surface (l·n < −0.1)"),
    Configuration("light_behind", "light behind the object (|n·h|^s > 4/255, n·h < 0)", geometric=False),
    Configuration("grazing_view", "grazing view (n·v < 0.1)"),
    Configuration("close_light", "point light very close (d < the object's radius)"),
    Configuration("directional_light", "a directional light"),
    Configuration("point_light", "a point light"),
    Configuration("clipped_sum", "sum clipped above 1", geometric=False),
    Configuration("fresnel_rise", "Fresnel rising (lit, (1 − h·v)^5 > 0.1)", geometric=False),
    Configuration("non_uniform_scale", "non-uniform scale (normal off by > 3°)"),
    Configuration("coarse_mesh", "coarse mesh (vertex normals ≥ 20° apart)"),
    Configuration("fine_mesh", "fine mesh (vertex normals 0.5°–15° apart)"),
)
NAMES = tuple(c.name for c in CONFIGURATIONS)
LABELS = {c.name: c.label for c in CONFIGURATIONS}
GEOMETRIC = tuple(c.name for c in CONFIGURATIONS if c.geometric)
MODEL_SPECIFIC = tuple(c.name for c in CONFIGURATIONS if not c.geometric)


@dataclass(frozen=True)
class Geometry:
    """What the visible pixels of one render are, in eye space (n visible pixels)."""

    covered: np.ndarray  # (h, w) bool, rows bottom to top (GL window order, as the rasteriser gives)
    epos: np.ndarray  # (n, 3)
    normal: np.ndarray  # (n, 3) unit: the interpolated normal, normalised
    triangle: np.ndarray  # (n,) mesh triangle index
    normal_spread: np.ndarray  # (n,) degrees: the widest angle between the visible triangle's vertex normals
    scale_turn: np.ndarray  # (n,) degrees: the normal by the model-view against by its inverse transpose
    radius: float  # the object's bounding radius (world units)


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    cos = np.einsum("...i,...i->...", a, b) / (np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1))
    return np.degrees(np.arccos(np.clip(np.nan_to_num(cos, nan=1.0), -1.0, 1.0)))


def geometry(scene: Scene, mesh, scale: float = RESOLUTION_SCALE) -> Geometry:
    """Rasterise ``scene`` at ``scale`` × its resolution (the oracle's pipeline, no lighting) and interpolate
    what coverage needs. The projection keeps the scene's aspect, so the same surface is seen."""
    width, height = (max(MIN_SIDE, int(round(x * scale))) for x in scene.resolution)
    matrices = {"model_matrix": scene.model_matrix, "view_matrix": scene.view_matrix,
                "projection_matrix": scene.projection_matrix}
    clip, eye, enorm = vertex_stage(matrices, mesh.positions, mesh.normals)
    idx = mesh.indices.astype(np.int64)
    unit = enorm / np.linalg.norm(enorm, axis=1, keepdims=True)
    tri_n = unit[idx]  # (t, 3, 3): each triangle's unit vertex normals, eye space
    spread = np.maximum.reduce([_angle(tri_n[:, 0], tri_n[:, 1]), _angle(tri_n[:, 1], tri_n[:, 2]),
                                _angle(tri_n[:, 0], tri_n[:, 2])])
    attrs = np.concatenate([eye, enorm], axis=1)[idx]
    tri_clip, tri_attrs, order = clip_near(clip[idx], attrs, np.arange(len(idx)))
    winner, bary, _ = rasterize(tri_clip, width, height, order)
    covered = winner >= 0
    t = winner[covered]
    pc = bary[covered] / tri_clip[t, :, 3]
    pc /= pc.sum(axis=1, keepdims=True)  # perspective-correct weights
    a = (pc[..., None] * tri_attrs[t]).sum(axis=1)
    epos, en = a[:, :3], a[:, 3:6]
    mv = (scene.view_matrix @ scene.model_matrix)[:3, :3]
    # the object-space normal is (MV)^T·en, so the model-view applied to it is (MV·MV^T)·en
    scale_turn = _angle(en, en @ (mv @ mv.T).T)
    p = np.asarray(mesh.positions, np.float64) @ scene.model_matrix[:3, :3].T + scene.model_matrix[:3, 3]
    centre = (p.min(axis=0) + p.max(axis=0)) / 2.0
    radius = float(np.linalg.norm(p - centre, axis=1).max())
    return Geometry(covered, epos, en / np.linalg.norm(en, axis=1, keepdims=True), order[t], spread[order[t]],
                    scale_turn, radius)


def behind_threshold(scene: Scene) -> float:
    """The n·h below which the light counts as behind the object (BEHIND_VISIBLE, BEHIND_NH)."""
    s = scene.material.shininess
    if s is None or s <= 0:
        return BEHIND_NH
    return -float(BEHIND_VISIBLE ** (1.0 / float(s)))


def pixel_configurations(scene: Scene, g: Geometry) -> dict:
    """Per configuration (but clipped_sum), a (n,) bool: where it holds on the visible pixels."""
    n, p = g.normal, g.epos
    v = -p / np.linalg.norm(p, axis=1, keepdims=True)
    none = np.zeros(len(p), bool)
    out: dict[str, np.ndarray] = {"unlit_side": none.copy(), "light_behind": none.copy(),
                                  "close_light": none.copy(), "directional_light": none.copy(),
                                  "point_light": none.copy(), "fresnel_rise": none.copy()}
    view = scene.view_matrix
    behind = behind_threshold(scene)
    with np.errstate(invalid="ignore", divide="ignore"):
        for light in scene.lights:
            if light.is_directional:  # what light.direction_eye uploads
                l = np.broadcast_to(light_direction(light.position, view)[:3], p.shape)
                d = None
            else:
                to_light = (view @ np.asarray(light.position, np.float64))[:3] - p
                d = np.linalg.norm(to_light, axis=1)
                l = to_light / d[:, None]
            h = l + v
            h /= np.linalg.norm(h, axis=1, keepdims=True)
            ln = np.einsum("ij,ij->i", l, n)
            nh = np.nan_to_num(np.einsum("ij,ij->i", n, h), nan=0.0)
            lit = ln > LIT_LN
            hv = np.nan_to_num(np.einsum("ij,ij->i", h, v), nan=1.0)
            out["fresnel_rise"] |= lit & ((1.0 - np.clip(hv, 0.0, 1.0)) ** 5 > FRESNEL_RISE)
            out["unlit_side"] |= ln < UNLIT_LN
            out["light_behind"] |= nh < behind
            out["directional_light" if d is None else "point_light"] |= lit
            if d is not None:
                out["close_light"] |= lit & (d < CLOSE_DISTANCE * g.radius)
    nv = np.einsum("ij,ij->i", n, v)
    out["grazing_view"] = nv < GRAZING_NV
    out["non_uniform_scale"] = g.scale_turn > NON_UNIFORM_DEGREES
    out["coarse_mesh"] = g.normal_spread >= COARSE_DEGREES
    out["fine_mesh"] = (g.normal_spread > FLAT_DEGREES) & (g.normal_spread <= FINE_DEGREES)
    return out


def measured(model=None) -> tuple:
    """The configurations measured for an assignment with lighting model ``model`` (None: it names none):
    the geometric ones always, a model-specific one only where the model lists it."""
    own = set(getattr(model, "coverage", ())) if model is not None else set()
    return tuple(n for n in NAMES if n in GEOMETRIC or n in own)


def not_measured(model=None) -> dict:
    """{model-specific configuration: why it is not measured} for those ``model`` does not define."""
    keep = set(measured(model))
    why = (f"the {model.name} lighting model does not define it" if model is not None else
           "the assignment names no lighting_model, so only the geometric configurations are measured")
    return {n: why for n in MODEL_SPECIFIC if n not in keep}


def scene_shares(scene: Scene, mesh, clipped: float | None = None, model=None) -> dict:
    """{"visible_pixels", "shares": {configuration: share of the visible pixels}} of one render;
    ``clipped``: the share where the reference's unclamped output exceeds CLIPPED_ABOVE (None: unknown).
    A configuration ``model`` does not measure (:func:`measured`) has share None."""
    g = geometry(scene, mesh)
    count = len(g.epos)
    masks = pixel_configurations(scene, g)
    shares: dict[str, float | None] = {name: (float(masks[name].sum()) / count if count else 0.0) for name in masks}
    shares["clipped_sum"] = clipped
    keep = measured(model)
    return {"visible_pixels": count, "shares": {name: shares.get(name) if name in keep else None for name in NAMES}}


def light_kinds(assignment, model=None) -> dict:
    """{"directional": reason or None, "point": reason or None}: why a kind cannot apply (None: it can).

    A kind applies when the lighting model allows it (``model.light_kinds``) and the shader can tell
    it: the interface uploads a light position with its w (a vec4). Without w, only the kinds the
    scenes use apply (the solution was written for them)."""
    used = {("directional" if li.is_directional else "point") for s in assignment.scenes for r in s.renders
            for li in r.lights}
    out = {}
    with_w = any(d.value.kind == "light" and d.value.field in ("position", "position_eye")
                 and (d.type.shape or (0,))[-1] == 4 for d in assignment.interface.declarations)
    directions = [d.value.text for d in assignment.interface.declarations
                  if d.value.kind == "light" and d.value.field in LIGHT_DIRECTIONS]
    for kind in ("directional", "point"):
        reason = None
        if model is not None and kind not in getattr(model, "light_kinds", ("directional", "point")):
            reason = f"the {model.name} model's lights are {' and '.join(model.light_kinds)} lights"
        elif kind == "point" and directions:
            reason = f"the interface binds {directions[0]}, the direction of a directional light: a point light has none"
        elif not with_w and kind not in used:
            reason = "the interface uploads no light position with its w, so the shader cannot tell the kinds apart"
        out[kind] = reason
    if not used:
        out = {k: "the scenes have no lights" for k in out}
    return out


def not_applicable(assignment, model=None) -> dict:
    """{configuration: why the assignment cannot show it} for those it cannot (the others are absent)."""
    kinds = light_kinds(assignment, model)
    out = {"directional_light": kinds["directional"], "point_light": kinds["point"], "close_light": kinds["point"]}
    if not any(r.lights for s in assignment.scenes for r in s.renders):
        out.update({k: "the scenes have no lights" for k in ("unlit_side", "light_behind")})
    return {k: v for k, v in out.items() if v}


def shown(shares: dict, needed: float) -> set:
    """The configurations a render's shares show (at least ``needed`` of its visible pixels)."""
    return {name for name, share in shares.items() if share is not None and share >= needed}


def assignment_coverage(assignment, per_scene: dict, model=None) -> dict:
    """The coverage report of an assignment from :func:`scene_shares` of each scene (an animation's
    frames: the largest share over its frames). ``per_scene[scene name]`` → [shares of each render]."""
    reasons = not_applicable(assignment, model)
    unmeasured = not_measured(model)
    scenes, configs = {}, []
    for scene in assignment.scenes:
        renders = per_scene[scene.name]
        merged = {}
        for name in NAMES:
            values = [r["shares"][name] for r in renders if r["shares"][name] is not None and name not in unmeasured]
            merged[name] = max(values) if values else None
        scenes[scene.name] = {"visible_pixels": min(r["visible_pixels"] for r in renders),
                              "needed_share": SHOWN_SHARE * scene.thresholds.max_failing_fraction,
                              "shares": merged}
    holes = []
    for c in CONFIGURATIONS:
        shown, best = [], (None, -1.0)
        for scene in assignment.scenes:
            info = scenes[scene.name]
            share = info["shares"][c.name]
            if share is None:
                continue
            if share > best[1]:
                best = (scene.name, share)
            if share >= info["needed_share"]:
                shown.append(scene.name)
        reason = reasons.get(c.name)
        was_measured = any(scenes[s.name]["shares"][c.name] is not None for s in assignment.scenes)
        hole = reason is None and was_measured and not shown
        configs.append({"name": c.name, "label": c.label, "geometric": c.geometric, "shown_by": shown, "hole": hole,
                        "not_applicable": reason, "measured": was_measured, "not_measured": unmeasured.get(c.name),
                        "best": {"scene": best[0], "share": best[1]} if best[0] else None})
        if hole:
            holes.append(c.name)
    return {"shown_share": SHOWN_SHARE, "configurations": configs, "scenes": scenes, "holes": holes}
