"""Assignments and scenes: the YAML data an instructor writes, validated, as plain objects.

An assignment file (``assignments/<name>.yaml``) names its lighting model and lists its
scenes; ``defaults`` is merged into every scene. YAML is read with ``yaml.SafeLoader``
(never the full loader: a TA's file must not run code) and checked against the schema
below, so a mistake is reported as ``file:line: scenes[2].light.position: ...``.

Nothing here renders; :meth:`Scene.uniforms` is the exact set of values the GL renderer
uploads and the NumPy oracle evaluates.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import yaml

from . import meshes
from .paths import ASSIGNMENTS_DIR

LIGHTING_MODELS = ("blinn_phong", "phong", "cel", "multi_light")
MAX_LIGHTS = 8


class SceneError(ValueError):
    """A YAML file that does not describe a valid assignment; the message names file and line."""


# --------------------------------------------------------------------------- YAML with lines

class _Map(dict):
    """A mapping that remembers the line of each key (1-based) for error messages."""

    line = 0
    key_lines: dict


# libyaml's parser when PyYAML has it (its wheels do): the same safe constructors and line
# marks, and 8x faster (55 against 7 ms for the four assignment files every worker reads at start)
class _LineLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    pass


def _construct_map(loader, node):
    loader.flatten_mapping(node)
    m = _Map()
    m.line = node.start_mark.line + 1
    m.key_lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, (str, int, float, bool)) or key is None:
            raise SceneError(f"line {key_node.start_mark.line + 1}: keys must be plain words")
        if key in m:
            raise SceneError(f"line {key_node.start_mark.line + 1}: key {key!r} given twice")
        m[key] = loader.construct_object(value_node, deep=True)
        m.key_lines[key] = key_node.start_mark.line + 1
    return m


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_map)


def load_yaml(path: Path):
    """Safe-load a YAML file; syntax errors become SceneError with file:line."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError(f"{path}: cannot read ({exc})") from None
    try:
        return yaml.load(text, Loader=_LineLoader)  # noqa: S506 - a SafeLoader subclass
    except SceneError as exc:
        raise SceneError(f"{path}:{str(exc)[5:]}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{path}:{mark.line + 1}" if mark else str(path)
        problem = getattr(exc, "problem", None) or str(exc)
        if isinstance(exc, yaml.constructor.ConstructorError) and "constructor for the tag" in problem:
            tag = problem.split("tag", 1)[1].strip(" '").replace("tag:yaml.org,2002:", "!!")
            raise SceneError(f"{where}: the YAML tag {tag} is not allowed: assignment files hold plain data "
                             f"(they are read with the safe loader, so a tag never runs code)") from None
        raise SceneError(f"{where}: YAML syntax error: {problem}") from None


# --------------------------------------------------------------------------- validation

class _Checker:
    """Reads typed values out of the loaded YAML, raising SceneError with file:line:path."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, where: str, line: int, message: str):
        raise SceneError(f"{self.path}:{line}: {where}: {message}")

    def line_of(self, parent, key) -> int:
        if isinstance(parent, _Map):
            return parent.key_lines.get(key, parent.line)
        return 0

    def get(self, parent, key, where, kind, default=..., line=0):
        if not isinstance(parent, dict) or key not in parent:
            if default is ...:
                self.fail(where, getattr(parent, "line", line), f"missing required key '{key}'")
            return default
        value = parent[key]
        here = f"{where}.{key}" if where else key
        return kind(self, value, here, self.line_of(parent, key))

    def no_unknown(self, m, allowed, where):
        for key in m:
            if key not in allowed:
                self.fail(where or "top level", self.line_of(m, key),
                          f"unknown key '{key}' (allowed: {', '.join(sorted(allowed))})")


def _number(c, v, where, line, lo=-math.inf, hi=math.inf, integer=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
        c.fail(where, line, f"expected {'an integer' if integer else 'a number'}, got {v!r}")
    if not math.isfinite(v) or not lo <= v <= hi:
        c.fail(where, line, f"{v!r} is outside [{lo}, {hi}]")
    return v


def num(lo=-math.inf, hi=math.inf):
    return lambda c, v, w, ln: float(_number(c, v, w, ln, lo, hi))


def integer(lo=-math.inf, hi=math.inf):
    return lambda c, v, w, ln: int(_number(c, v, w, ln, lo, hi, integer=True))


def vec(n_allowed, lo=-math.inf, hi=math.inf):
    def read(c, v, where, line):
        if not isinstance(v, list) or len(v) not in n_allowed:
            c.fail(where, line, f"expected a list of {' or '.join(map(str, n_allowed))} numbers, got {v!r}")
        return tuple(float(_number(c, x, f"{where}[{i}]", line, lo, hi)) for i, x in enumerate(v))
    return read


def text(c, v, where, line):
    if not isinstance(v, str) or not v.strip():
        c.fail(where, line, f"expected text, got {v!r}")
    return v.strip()


def boolean(c, v, where, line):
    if not isinstance(v, bool):
        c.fail(where, line, f"expected true or false, got {v!r}")
    return v


def mapping(c, v, where, line):
    if not isinstance(v, dict):
        c.fail(where, line, f"expected a mapping, got {type(v).__name__}")
    return v


def color(c, v, where, line):
    rgb = vec((3, 4), 0.0, 100.0)(c, v, where, line)
    return rgb[:3] + (rgb[3] if len(rgb) == 4 else 1.0,)


def _deep_merge(base, over):
    if isinstance(base, dict) and isinstance(over, dict):
        out = _Map(base)
        out.line = getattr(over, "line", getattr(base, "line", 0))
        out.key_lines = {**getattr(base, "key_lines", {}), **getattr(over, "key_lines", {})}
        for k, v in over.items():
            out[k] = _deep_merge(base[k], v) if k in base else v
        return out
    return over


# --------------------------------------------------------------------------- the objects

@dataclass(frozen=True)
class Light:
    position: tuple  # world space; w = 0 directional, w = 1 point
    Ia: tuple
    Id: tuple
    Is: tuple

    @property
    def is_directional(self) -> bool:
        return self.position[3] == 0.0


DECOY_LIGHT = Light((0.3, -1.0, 0.6, 0.0), (0.25, 0.0, 0.25, 1.0), (0.6, 0.0, 0.6, 1.0), (0.6, 0.6, 0.0, 1.0))


@dataclass(frozen=True)
class Material:
    Ka: tuple
    Kd: tuple
    Ks: tuple
    shininess: float
    cel_levels: int | None = None


@dataclass(frozen=True)
class Camera:
    eye: tuple
    target: tuple
    up: tuple
    fov_y: float  # degrees
    near: float
    far: float


@dataclass(frozen=True)
class Thresholds:
    """The pass rule of a scene (see docs/accuracy.md for how each default was measured)."""

    tolerance: float  # allowed excess over the reference's neighbourhood range, in 1/255
    shift_radius: int  # neighbourhood radius in pixels (1 = 3x3)
    max_failing_fraction: float  # of the compared region's pixels
    min_ssim: float  # a floor: SSIM is reported, the gate decides, this catches gross errors


@dataclass(frozen=True)
class PartialCredit:
    max_failing_fraction: float
    fraction: float  # of the scene's points


@dataclass(frozen=True)
class MeshSpec:
    kind: str  # uv_sphere | torus | cube | obj
    params: tuple  # sorted (key, value) pairs
    file: Path | None = None
    file_digest: str = ""  # sha256 of the OBJ file's bytes, read once when the YAML is parsed

    def build(self) -> meshes.Mesh:
        p = dict(self.params)
        if self.kind == "uv_sphere":
            return meshes.uv_sphere(int(p.get("stacks", 32)), int(p.get("slices", 64)), p.get("radius", 1.0))
        if self.kind == "torus":
            return meshes.torus(p.get("major_radius", 1.0), p.get("minor_radius", 0.4),
                                int(p.get("major_segments", 64)), int(p.get("minor_segments", 32)))
        if self.kind == "cube":
            return meshes.smooth_cube(p.get("size", 1.0))
        return meshes.load_obj(self.file)

    def describe(self) -> str:
        if self.kind == "obj":
            return f"model {self.file.name}"
        p = dict(self.params)
        if self.kind == "uv_sphere":
            return f"UV sphere {int(p.get('stacks', 32))}x{int(p.get('slices', 64))}"
        if self.kind == "torus":
            return "torus"
        return "cube with smooth corner normals"

    def key(self) -> str:
        """What identifies the geometry: parameters, or the OBJ file's bytes."""
        if self.kind == "obj":
            return "obj:" + self.file_digest
        return json.dumps([self.kind, list(self.params)])


@dataclass(frozen=True)
class Transform:
    translate: tuple = (0.0, 0.0, 0.0)
    rotate: tuple = ()  # ((axis, degrees), ...) applied in order
    scale: tuple = (1.0, 1.0, 1.0)

    def matrix(self) -> np.ndarray:
        m = translation(self.translate)
        for axis, degrees in self.rotate:
            m = m @ rotation(axis, degrees)
        return m @ np.diag([*self.scale, 1.0])


@dataclass(frozen=True)
class Scene:
    assignment: str
    lighting_model: str
    name: str
    tests: str  # one sentence: what this scene shows
    mesh: MeshSpec
    transform: Transform
    camera: Camera
    lights: tuple
    material: Material
    resolution: tuple  # (width, height)
    points: float
    thresholds: Thresholds
    partial: PartialCredit | None
    hidden: bool
    msaa: int
    background: tuple
    line: int = 0  # where the scene starts in its YAML file

    @cached_property
    def model_matrix(self) -> np.ndarray:
        return self.transform.matrix()

    @cached_property
    def view_matrix(self) -> np.ndarray:
        c = self.camera
        return look_at(c.eye, c.target, c.up)

    @cached_property
    def projection_matrix(self) -> np.ndarray:
        c = self.camera
        w, h = self.resolution
        return perspective(c.fov_y, w / h, c.near, c.far)

    def uniforms(self) -> dict:
        """Uniform name -> float64 array, exactly as the fixed GLSL interface names them."""
        m = self.material
        u = {
            "model_matrix": self.model_matrix,
            "view_matrix": self.view_matrix,
            "projection_matrix": self.projection_matrix,
            "Ka": np.array(m.Ka), "Kd": np.array(m.Kd), "Ks": np.array(m.Ks),
            "shininess": np.array(m.shininess),
        }
        if self.lighting_model == "multi_light":
            # Slots past num_lights hold a bright decoy, not zeros: a loop to MAX_LIGHTS must show.
            pad = [DECOY_LIGHT] * (MAX_LIGHTS - len(self.lights))
            lights = list(self.lights) + pad
            u["num_lights"] = np.array(len(self.lights))
            for name, attr in (("light_position", "position"), ("Ia", "Ia"), ("Id", "Id"), ("Is", "Is")):
                u[name] = np.array([getattr(li, attr) for li in lights])
        else:
            li = self.lights[0]
            u.update(light_position=np.array(li.position), Ia=np.array(li.Ia), Id=np.array(li.Id),
                     Is=np.array(li.Is))
        if self.lighting_model == "cel":
            u["cel_levels"] = np.array(m.cel_levels)
        return u

    def canonical(self) -> dict:
        """Everything that decides the reference image, as JSON-able data (for hashing)."""
        return {
            "lighting_model": self.lighting_model,
            "mesh": self.mesh.key(),
            "uniforms": {k: np.asarray(v, dtype=np.float64).round(9).tolist() for k, v in self.uniforms().items()},
            "resolution": list(self.resolution),
            "msaa": self.msaa,
            "background": list(self.background),
        }

    @cached_property
    def render_hash(self) -> str:
        return hashlib.sha256(json.dumps(self.canonical(), sort_keys=True).encode()).hexdigest()


@dataclass(frozen=True)
class Assignment:
    name: str
    title: str
    lighting_model: str
    summary: str
    scenes: tuple
    path: Path
    strict: bool = False  # portability warnings (grader/portability.py) fail the assignment

    def scene(self, name: str) -> Scene:
        for s in self.scenes:
            if s.name == name:
                return s
        raise KeyError(name)

    @property
    def max_score(self) -> float:
        return sum(s.points for s in self.scenes)


# --------------------------------------------------------------------------- matrices

def translation(t) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = t
    return m


def rotation(axis, degrees) -> np.ndarray:
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    x, y, z = a
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    r = np.array([
        [c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
        [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
        [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)],
    ])
    m = np.eye(4)
    m[:3, :3] = r
    return m


def look_at(eye, target, up) -> np.ndarray:
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    f = target - eye
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fov_y_degrees, aspect, near, far) -> np.ndarray:
    f = 1.0 / math.tan(math.radians(fov_y_degrees) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


# --------------------------------------------------------------------------- parsing

_SCENE_KEYS = {"name", "tests", "mesh", "model", "camera", "light", "lights", "material", "resolution",
               "points", "thresholds", "partial_credit", "hidden", "msaa", "background"}


def _read_light(c, v, where, line):
    mapping(c, v, where, line)
    c.no_unknown(v, {"position", "Ia", "Id", "Is"}, where)
    pos = c.get(v, "position", where, vec((4,)))
    if pos[3] not in (0.0, 1.0):
        c.fail(f"{where}.position", c.line_of(v, "position"), "w must be 0 (directional) or 1 (point)")
    if pos[3] == 0.0 and not any(pos[:3]):
        c.fail(f"{where}.position", c.line_of(v, "position"), "a directional light needs a non-zero direction")
    return Light(pos, c.get(v, "Ia", where, color), c.get(v, "Id", where, color), c.get(v, "Is", where, color))


def _read_mesh(c, v, where, line, base: Path):
    mapping(c, v, where, line)
    kind = c.get(v, "kind", where, text)
    allowed = {"uv_sphere": {"stacks", "slices", "radius"},
               "torus": {"major_radius", "minor_radius", "major_segments", "minor_segments"},
               "cube": {"size"}, "obj": {"file"}}
    if kind not in allowed:
        c.fail(f"{where}.kind", c.line_of(v, "kind"), f"unknown mesh kind {kind!r} (one of {', '.join(allowed)})")
    c.no_unknown(v, allowed[kind] | {"kind"}, where)
    if kind == "obj":
        rel = c.get(v, "file", where, text)
        f = (base / rel).resolve()
        if not f.is_file():
            c.fail(f"{where}.file", c.line_of(v, "file"), f"no such model file {rel!r}")
        return MeshSpec("obj", (), f, hashlib.sha256(f.read_bytes()).hexdigest())
    params = {}
    for key in sorted(allowed[kind]):
        if key in v:
            integral = key in ("stacks", "slices", "major_segments", "minor_segments")
            params[key] = c.get(v, key, where, integer(2, 4096) if integral else num(1e-6, 1e6))
    return MeshSpec(kind, tuple(sorted(params.items())))


def _read_scene(c, raw, where, model: str, base: Path, assignment: str) -> Scene:
    c.no_unknown(raw, _SCENE_KEYS, where)
    name = c.get(raw, "name", where, text)
    if not name.replace("_", "").isalnum():
        c.fail(f"{where}.name", c.line_of(raw, "name"), "use letters, digits and _ only (it names files)")
    where = f"scenes[{name}]"
    cam = c.get(raw, "camera", where, mapping)
    c.no_unknown(cam, {"eye", "target", "up", "fov_y", "near", "far"}, f"{where}.camera")
    w = f"{where}.camera"
    camera = Camera(c.get(cam, "eye", w, vec((3,))), c.get(cam, "target", w, vec((3,)), (0.0, 0.0, 0.0)),
                    c.get(cam, "up", w, vec((3,)), (0.0, 1.0, 0.0)), c.get(cam, "fov_y", w, num(1, 170), 40.0),
                    c.get(cam, "near", w, num(1e-6, 1e6), 0.1), c.get(cam, "far", w, num(1e-6, 1e7), 100.0))
    if camera.near >= camera.far:
        c.fail(w, cam.line, "near must be less than far")
    forward = np.subtract(camera.target, camera.eye)
    if np.linalg.norm(forward) == 0 or np.linalg.norm(np.cross(forward, camera.up)) < 1e-9:
        c.fail(w, cam.line, "eye, target and up must not be collinear")

    tr = c.get(raw, "model", where, mapping, _Map())
    c.no_unknown(tr, {"translate", "rotate", "scale"}, f"{where}.model")
    rotations = []
    for i, r in enumerate(c.get(tr, "rotate", f"{where}.model", lambda c_, v, w_, ln: v, [])):
        rw = f"{where}.model.rotate[{i}]"
        mapping(c, r, rw, tr.line)
        c.no_unknown(r, {"axis", "degrees"}, rw)
        axis = c.get(r, "axis", rw, vec((3,)))
        if not any(axis):
            c.fail(rw, r.line, "the rotation axis must not be zero")
        rotations.append((axis, c.get(r, "degrees", rw, num(-3600, 3600))))
    scale = c.get(tr, "scale", f"{where}.model", vec((3,)), (1.0, 1.0, 1.0))
    if any(abs(s) < 1e-12 for s in scale):
        c.fail(f"{where}.model.scale", c.line_of(tr, "scale"), "a zero scale collapses the model")
    transform = Transform(c.get(tr, "translate", f"{where}.model", vec((3,)), (0.0, 0.0, 0.0)), tuple(rotations),
                          scale)

    if model == "multi_light":
        if "light" in raw:
            c.fail(where, c.line_of(raw, "light"), "multi_light scenes list 'lights:', not 'light:'")
        raw_lights = c.get(raw, "lights", where, lambda c_, v, w_, ln: v)
        if not isinstance(raw_lights, list) or not 1 <= len(raw_lights) <= MAX_LIGHTS:
            c.fail(f"{where}.lights", c.line_of(raw, "lights"), f"expected a list of 1 to {MAX_LIGHTS} lights")
        lights = tuple(_read_light(c, li, f"{where}.lights[{i}]", c.line_of(raw, "lights"))
                       for i, li in enumerate(raw_lights))
    else:
        if "lights" in raw:
            c.fail(where, c.line_of(raw, "lights"), "this lighting model has one 'light:'")
        lights = (c.get(raw, "light", where, _read_light),)

    mat = c.get(raw, "material", where, mapping)
    mw = f"{where}.material"
    c.no_unknown(mat, {"Ka", "Kd", "Ks", "shininess", "cel_levels"}, mw)
    cel_levels = None
    if model == "cel":
        cel_levels = c.get(mat, "cel_levels", mw, integer(1, 256))
    elif "cel_levels" in mat:
        c.fail(mw, c.line_of(mat, "cel_levels"), "cel_levels belongs to the cel assignment only")
    material = Material(c.get(mat, "Ka", mw, color), c.get(mat, "Kd", mw, color), c.get(mat, "Ks", mw, color),
                        c.get(mat, "shininess", mw, num(0, 1e6)), cel_levels)

    th = c.get(raw, "thresholds", where, mapping)
    tw = f"{where}.thresholds"
    c.no_unknown(th, {"tolerance", "shift_radius", "max_failing_fraction", "min_ssim"}, tw)
    thresholds = Thresholds(c.get(th, "tolerance", tw, num(0, 255)), c.get(th, "shift_radius", tw, integer(0, 8)),
                            c.get(th, "max_failing_fraction", tw, num(0, 1)), c.get(th, "min_ssim", tw, num(-1, 1)))
    partial = None
    if raw.get("partial_credit") is not None:
        pc = c.get(raw, "partial_credit", where, mapping)
        pw = f"{where}.partial_credit"
        c.no_unknown(pc, {"max_failing_fraction", "fraction"}, pw)
        partial = PartialCredit(c.get(pc, "max_failing_fraction", pw, num(0, 1)), c.get(pc, "fraction", pw, num(0, 1)))
    res = c.get(raw, "resolution", where, vec((2,), 8, 4096))
    msaa = c.get(raw, "msaa", where, integer(0, 16), 0)
    if msaa not in (0, 2, 4):
        c.fail(f"{where}.msaa", c.line_of(raw, "msaa"), "msaa is 0 (off), 2 or 4")
    return Scene(
        assignment=assignment, lighting_model=model, name=name, tests=c.get(raw, "tests", where, text),
        mesh=c.get(raw, "mesh", where, lambda c_, v, w_, ln: _read_mesh(c_, v, w_, ln, base)),
        transform=transform, camera=camera, lights=lights, material=material,
        resolution=(int(res[0]), int(res[1])), points=c.get(raw, "points", where, num(0, 1000), 1.0),
        thresholds=thresholds, partial=partial, hidden=c.get(raw, "hidden", where, boolean, False), msaa=msaa,
        background=c.get(raw, "background", where, vec((3,), 0, 1), (0.0, 0.0, 0.0)), line=raw.line,
    )


def parse_assignment(path: Path) -> Assignment:
    """Read and validate one assignment YAML file."""
    path = Path(path)
    c = _Checker(path)
    doc = load_yaml(path)
    if not isinstance(doc, dict):
        raise SceneError(f"{path}:1: expected a mapping at the top level")
    c.no_unknown(doc, {"assignment", "title", "lighting_model", "summary", "defaults", "scenes", "strict"}, "")
    name = c.get(doc, "assignment", "", text)
    model = c.get(doc, "lighting_model", "", text)
    if model not in LIGHTING_MODELS:
        c.fail("lighting_model", c.line_of(doc, "lighting_model"), f"one of {', '.join(LIGHTING_MODELS)}")
    defaults = c.get(doc, "defaults", "", mapping, _Map())
    raw_scenes = doc.get("scenes")
    if not isinstance(raw_scenes, list) or not raw_scenes:
        c.fail("scenes", c.line_of(doc, "scenes") or 1, "expected a non-empty list of scenes")
    scenes, seen = [], set()
    for i, raw in enumerate(raw_scenes):
        if not isinstance(raw, dict):
            c.fail(f"scenes[{i}]", c.line_of(doc, "scenes"), "each scene is a mapping")
        merged = _deep_merge(copy.deepcopy(defaults), raw)
        scene = _read_scene(c, merged, f"scenes[{i}]", model, path.parent, name)
        if scene.name in seen:
            c.fail(f"scenes[{i}].name", raw.line, f"duplicate scene name {scene.name!r}")
        seen.add(scene.name)
        scenes.append(scene)
    return Assignment(name, c.get(doc, "title", "", text), model, c.get(doc, "summary", "", text, ""),
                      tuple(scenes), path, strict=c.get(doc, "strict", "", boolean, False))


def assignment_names(directory: Path = ASSIGNMENTS_DIR) -> list[str]:
    """Assignment names in the lecture's order (blinn_phong, phong, cel, multi_light), then any others."""
    names = {p.stem for p in Path(directory).glob("*.yaml")}
    return [n for n in LIGHTING_MODELS if n in names] + sorted(names - set(LIGHTING_MODELS))


def load_assignment(name: str, directory: Path = ASSIGNMENTS_DIR) -> Assignment:
    path = Path(directory) / f"{name}.yaml"
    if not path.is_file():
        raise SceneError(f"unknown assignment {name!r} (have: {', '.join(assignment_names(directory))})")
    a = parse_assignment(path)
    if a.name != name:
        raise SceneError(f"{path}:1: 'assignment: {a.name}' must match the file name '{name}'")
    return a
