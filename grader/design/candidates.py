"""Candidate scenes for ``grader design``, drawn from the search ranges (pure: seeded, no GL, no files).

A candidate starts from one of the assignment's still scenes (its *template*: what the search does not
vary, i.e. textures, per-scene thresholds, resolution, MSAA, background and the fields of its lights the
model needs beyond position and colour, stays the template's) and draws anew its mesh, its model
transform, its camera, every light's kind, position and colours, its material and its per-scene uniforms.
Numbers are rounded as they will be written, so what is evaluated is exactly what the instructor pastes.
A light field that is a direction (the assignment's ``light_directions``: its lighting model's, or the
``design:`` key's) turns as its light did; a spotlight the template aimed at its object stays aimed at the
same place on the object, however near or far its light now is.
"""

from __future__ import annotations

import copy
import math

import numpy as np

from ..course.model import Transform
from .ranges import LIGHT_COLOURS, Ranges, extent

SEARCHED = ("name", "tests", "hidden", "points", "frames", "mesh", "model", "camera", "light", "lights", "material",
            "uniforms")
NON_UNIFORM_SHARE = 0.5  # of the candidates, where the ranges allow a non-uniform scale
BEHIND_DEGREES = 60.0  # a back-lit candidate's lights: within this of the direction away from the eye
UP = np.array([0.0, 1.0, 0.0])


def _unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _r(x, digits=3):
    return [round(float(v), digits) + 0.0 for v in np.ravel(x)]  # + 0.0: no "-0.0" in the YAML


def _between(rng, lo, hi, log=False):
    if hi <= lo:
        return float(lo)
    if log and lo > 0 and hi / lo > 4:
        return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))
    return float(rng.uniform(lo, hi))


def _rotation_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rotation taking unit a to unit b (Rodrigues; the identity when they agree, a half turn when opposite)."""
    v, c = np.cross(a, b), float(np.dot(a, b))
    if c < -1 + 1e-9:
        axis = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        axis /= np.linalg.norm(axis)
        return 2.0 * np.outer(axis, axis) - np.eye(3)
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1.0 + c)


def _colour(rng, value, span, digits=2):
    lo, hi = span
    out = [round(_between(rng, lo, hi), digits) for _ in range(3)]
    return out + [value[3]] if isinstance(value, list) and len(value) == 4 else out


def _behind(rng: np.random.Generator, towards_eye: np.ndarray) -> np.ndarray:
    """A unit direction at most BEHIND_DEGREES from the one pointing away from the eye."""
    while True:
        u = _unit(rng)
        if float(u @ -towards_eye) >= math.cos(math.radians(BEHIND_DEGREES)):
            return u


def _reach(radius: float, towards: np.ndarray) -> float:
    """The angle (radians) the object's bounding sphere spans about its centre, seen from a light ``towards`` away."""
    d = float(np.linalg.norm(towards))
    return math.pi / 2 if d <= radius else math.asin(radius / d)


def _direction(value, turn: np.ndarray, towards=None, reach=(0.0, 0.0)) -> list:
    """A light's direction field (``light_directions``) for its moved light, turned as the light was: a spotlight
    keeps its aim relative to the object. ``towards``: from a moved positional light to the object's centre;
    ``reach``: the object's angular radius as the template's light saw it and as the moved light sees it. A
    direction the template aimed at its object (within the first) is aimed at the same place on the object: its
    angle off the centre scaled by second / first, so the axis passes through the object however near or far the
    light now is. Its length is kept (a direction that is not normalised must still show), a fourth number too."""
    v = np.asarray(value, np.float64).reshape(-1)
    length = float(np.linalg.norm(v[:3])) or 1.0
    xyz = turn @ v[:3]
    if towards is not None and reach[0] > 0 and float(np.linalg.norm(towards)) > 0:
        c = np.asarray(towards, np.float64) / float(np.linalg.norm(towards))
        x = xyz / (float(np.linalg.norm(xyz)) or 1.0)
        off = math.acos(float(np.clip(x @ c, -1.0, 1.0)))
        if off <= reach[0] + 1e-9:  # the template's spot was on its object: keep it on the same place
            side = x - (x @ c) * c
            side = side / (float(np.linalg.norm(side)) or 1.0)
            off *= reach[1] / reach[0]
            xyz = (math.cos(off) * c + math.sin(off) * side) * length
    return _r(xyz) + [float(x) for x in v[3:]]


def candidate(ranges: Ranges, rng: np.random.Generator, name: str, positions_of, light_directions=(),
              back_lit: bool = False) -> dict:
    """One candidate scene as a plain YAML mapping (what is written under ``scenes:``); ``back_lit``: every
    light comes from behind the object as the camera sees it (within BEHIND_DEGREES of straight behind)."""
    raw, merged, scene = ranges.templates[int(rng.integers(len(ranges.templates)))]
    mesh_raw, mesh_spec = ranges.meshes[int(rng.integers(len(ranges.meshes)))]
    positions = positions_of(mesh_spec)

    model_in = merged.get("model") or {}
    translate = _r(model_in.get("translate", [0.0, 0.0, 0.0]))
    scale = _r(model_in.get("scale", [1.0, 1.0, 1.0]), 2)
    if ranges.scale and rng.random() < NON_UNIFORM_SHARE:
        scale = [round(_between(rng, *ranges.scale, log=True), 2) for _ in range(3)]
    axis = _r(_unit(rng))
    degrees = round(float(rng.uniform(0.0, 360.0)), 1)
    model = {"translate": translate, "rotate": [{"axis": axis, "degrees": degrees}], "scale": scale}
    m = Transform(tuple(translate), ((tuple(axis), degrees),), tuple(scale)).matrix()
    centre, radius = extent(positions, m)

    cam_in = merged.get("camera") or {}
    fov = round(_between(rng, *ranges.fov_y), 1)
    size = _between(rng, *ranges.framing)
    distance = radius / (size * math.tan(math.radians(fov) / 2.0))
    while True:  # a view straight up or down has no look-at frame with y up
        direction = _unit(rng)
        if abs(float(direction @ UP)) < 0.95:
            break
    eye = centre + direction * distance
    near = max(0.01, min(float(cam_in.get("near", 0.1)), 0.5 * (distance - radius)))
    far = max(float(cam_in.get("far", 100.0)), 2.0 * (distance + radius))
    camera = {"eye": _r(eye), "target": _r(centre), "up": [0.0, 1.0, 0.0], "fov_y": fov,
              "near": round(near, 3), "far": round(far, 1)}

    template_lights = [merged["light"]] if "light" in merged else list(merged.get("lights") or [])
    template_centre, template_radius = extent(positions_of(scene.mesh), scene.model_matrix)
    lights = []
    for li in template_lights:
        li = copy.deepcopy(li)
        kind = ranges.light_kinds[int(rng.integers(len(ranges.light_kinds)))]
        u = _behind(rng, direction) if back_lit else _unit(rng)
        old = np.asarray(li["position"][:3], np.float64)
        was_directional = li["position"][3] == 0
        old_dir = old if was_directional else old - template_centre
        if kind == "directional":
            li["position"] = _r(u * _between(rng, *ranges.direction_length)) + [0.0]
        else:
            q = _between(rng, *ranges.light_distance, log=True)
            li["position"] = _r(centre + u * q * radius) + [1.0]
        turn = _rotation_between(old_dir / (np.linalg.norm(old_dir) or 1.0), u)
        towards = None if kind == "directional" or was_directional else \
            centre - np.asarray(li["position"][:3], np.float64)
        reach = (_reach(template_radius, template_centre - old), _reach(radius, towards)) if towards is not None \
            else (0.0, 0.0)
        for f in light_directions:  # a spotlight keeps its aim at the object
            if f in li:
                li[f] = _direction(li[f], turn, towards, reach)
        for f in LIGHT_COLOURS:
            if f in li and f in ranges.lights:
                li[f] = _colour(rng, li[f], ranges.lights[f])
        lights.append(li)

    out = {k: copy.deepcopy(v) for k, v in raw.items() if k not in SEARCHED}
    out = {"name": name, "points": 1, "mesh": copy.deepcopy(mesh_raw), "model": model, "camera": camera, **out}
    if "light" in merged:
        out["light"] = lights[0]
    elif lights:
        out["lights"] = lights
    if merged.get("material") is not None:
        material = {}
        for f, value in merged["material"].items():
            if f in ranges.material and isinstance(value, list):
                material[f] = _colour(rng, value, ranges.material[f])
            elif f in ranges.material and isinstance(value, (int, float)) and not isinstance(value, bool):
                material[f] = round(_between(rng, *ranges.material[f], log=True), 2 if f != "shininess" else 1)
            else:
                material[f] = copy.deepcopy(value)
        out["material"] = material
    if merged.get("uniforms") is not None:
        out["uniforms"] = {f: (ranges.uniforms[f][int(rng.integers(len(ranges.uniforms[f])))]
                               if f in ranges.uniforms else copy.deepcopy(v)) for f, v in merged["uniforms"].items()}
    return out


def _turn(rng: np.random.Generator, v: np.ndarray, sigma_degrees: float) -> np.ndarray:
    """``v`` turned about a random axis perpendicular to it by an angle drawn from N(0, sigma)."""
    n = np.linalg.norm(v)
    if n == 0:
        return v
    axis = np.cross(v / n, _unit(rng))
    axis /= np.linalg.norm(axis) or 1.0
    angle = math.radians(rng.normal(0.0, sigma_degrees))
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return (np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k) @ v


MUTATION = {"view_degrees": 15.0, "light_degrees": 20.0, "log_distance": 0.15, "range_share": 0.15}


def mutate(ranges: Ranges, rng: np.random.Generator, parent: dict, parent_scene, name: str, positions_of,
           light_directions=()) -> dict:
    """A near copy of a candidate: the camera turned about the object (MUTATION's spreads), its field of view and
    distance moved, every light turned and moved, the material's and the lights' numbers jittered, all within
    the ranges; the mesh, the model transform and the template's other keys stay."""
    c = copy.deepcopy(parent)
    c["name"] = name
    c.pop("tests", None)
    centre, radius = extent(positions_of(parent_scene.mesh), parent_scene.model_matrix)
    cam = c["camera"]
    offset = np.asarray(cam["eye"], np.float64) - centre
    distance = float(np.linalg.norm(offset))
    for _ in range(20):  # keep away from straight up and down (look-at needs y up)
        turned = _turn(rng, offset, MUTATION["view_degrees"])
        if abs(float(turned @ UP)) < 0.95 * np.linalg.norm(turned):
            break
    else:
        turned = offset
    lo, hi = ranges.fov_y
    fov = float(np.clip(cam["fov_y"] + rng.normal(0.0, MUTATION["range_share"] * (hi - lo)), lo, hi))
    distance *= math.tan(math.radians(cam["fov_y"]) / 2.0) / math.tan(math.radians(fov) / 2.0)  # same framing
    size = radius / (distance * math.tan(math.radians(fov) / 2.0)) * math.exp(rng.normal(0.0, 0.08))
    size = float(np.clip(size, *ranges.framing))
    distance = radius / (size * math.tan(math.radians(fov) / 2.0))
    eye = centre + turned / np.linalg.norm(turned) * distance
    cam.update(eye=_r(eye), fov_y=round(fov, 1), near=round(max(0.01, min(cam["near"], 0.5 * (distance - radius))), 3),
               far=round(max(cam["far"], 2.0 * (distance + radius)), 1))
    for li in ([c["light"]] if "light" in c else c.get("lights") or []):
        pos = np.asarray(li["position"], np.float64)
        if pos[3] == 0:
            old = pos[:3]
            new = _turn(rng, old, MUTATION["light_degrees"])
            li["position"] = _r(new) + [0.0]
        else:
            old = pos[:3] - centre
            q = float(np.clip(np.linalg.norm(old) / radius * math.exp(rng.normal(0.0, MUTATION["log_distance"])),
                              *ranges.light_distance))
            new = _turn(rng, old, MUTATION["light_degrees"])
            new = new / np.linalg.norm(new) * q * radius
            li["position"] = _r(centre + new) + [1.0]
        turn = _rotation_between(old / np.linalg.norm(old), new / np.linalg.norm(new))
        towards = None if pos[3] == 0 else centre - np.asarray(li["position"][:3], np.float64)
        reach = (_reach(radius, -old), _reach(radius, towards)) if towards is not None else (0.0, 0.0)
        for f in light_directions:
            if f in li:
                li[f] = _direction(li[f], turn, towards, reach)
        for f in LIGHT_COLOURS:
            if f in li and f in ranges.lights:
                li[f] = _jitter(rng, li[f], ranges.lights[f])
    for f, value in (c.get("material") or {}).items():
        if f in ranges.material:
            c["material"][f] = _jitter(rng, value, ranges.material[f], 1 if f == "shininess" else 2)
    return c


def _jitter(rng, value, span, digits=2):
    lo, hi = span
    step = MUTATION["range_share"] * (hi - lo)
    if isinstance(value, list):
        out = [round(float(np.clip(x + rng.normal(0.0, step), lo, hi)), digits) for x in value[:3]]
        return out + value[3:4]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return round(float(np.clip(value + rng.normal(0.0, step), lo, hi)), digits)
    return value
