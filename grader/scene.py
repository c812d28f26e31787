"""Assignments and scenes: the YAML data an instructor writes, validated, as plain objects.

An assignment file (``assignments/<name>.yaml``) declares its GLSL interface (the course's
own names: :mod:`grader.interface`), optionally names a lighting model (:mod:`grader.lighting`)
and lists its scenes; ``defaults`` is merged into every scene. YAML is read with ``yaml.SafeLoader``
(never the full loader: a TA's file must not run code) and checked against the schema
below, so a mistake is reported as ``file:line: scenes[2].light.position: ...``.

Nothing here renders; :meth:`Scene.uniforms` is the exact set of values the GL renderer
uploads, in the interface's names (docs/assignments.md is the instructor's reference).
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
import math
import re
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

import numpy as np
import yaml

from . import meshes
from .textures import Texture
from .interface import (MAX_COUNT, STREAMS, Interface, InterfaceError, UniformDecl, check_name, coerce,
                        light_field_value, normalise_version, parse_type, parse_value, scene_value)
from .paths import ASSIGNMENTS_DIR

if TYPE_CHECKING:
    from .lighting import LightingModel


class SceneError(ValueError):
    """A YAML file that does not describe a valid assignment; the message names file and line."""


# --------------------------------------------------------------------------- YAML with lines

class _Map(dict):
    """A mapping that remembers the line of each key (1-based) for error messages."""

    line = 0
    key_lines: dict


# libyaml's parser when PyYAML has it (its wheels do): the same safe constructors and line
# marks, and 8x faster (55 against 7 ms for the four assignment files every worker reads at start)
if TYPE_CHECKING:  # the type checker sees the Python loader, whose methods the C one shares
    _SafeLoader = yaml.SafeLoader
else:
    _SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _LineLoader(_SafeLoader):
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


def load_yaml(path: Path, content: str | None = None):
    """Safe-load a YAML file (or ``content`` as if it were that file); syntax errors become SceneError with file:line."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8") if content is None else content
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

    def fail(self, where: str, line: int, message: str) -> NoReturn:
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
                          f"unknown key '{key}' (allowed: {', '.join(sorted(allowed)) or 'none here'})")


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

def _fields(base: dict, extra: tuple) -> dict:
    out = {k: v for k, v in base.items() if v is not None}
    out.update(extra)
    return out


@dataclass(frozen=True)
class Light:
    position: tuple  # world space; w = 0 directional, w = 1 point
    Ia: tuple | None = None  # colours, RGBA
    Id: tuple | None = None
    Is: tuple | None = None
    extra: tuple = ()  # ((field, value), ...): whatever else the course's interface reads of a light

    @property
    def is_directional(self) -> bool:
        return self.position[3] == 0.0

    def fields(self) -> dict:
        return _fields({"position": self.position, "Ia": self.Ia, "Id": self.Id, "Is": self.Is}, self.extra)


@dataclass(frozen=True)
class Material:
    Ka: tuple | None = None
    Kd: tuple | None = None
    Ks: tuple | None = None
    shininess: float | None = None
    extra: tuple = ()  # ((field, value), ...)

    def fields(self) -> dict:
        return _fields({"Ka": self.Ka, "Kd": self.Kd, "Ks": self.Ks, "shininess": self.shininess}, self.extra)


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


# A scene that gives no thresholds gets these: the rule calibrated on the lecture's four assignments
# (docs/accuracy.md, "Calibration"); an instructor confirms them for a new assignment with `grader calibrate`.
DEFAULT_THRESHOLDS = Thresholds(tolerance=3.0, shift_radius=1, max_failing_fraction=0.01, min_ssim=0.90)
DEFAULT_RESOLUTION = (256, 256)
# The version of the code that turns a scene's declared values into what is drawn: the matrices, the
# uniforms' values, the meshes, the procedural textures, the light orbits. A scene's identity
# (Scene.render_hash: the reference images' and the caches' keys) is its declared values and this
# number, never the computed floats; bump it when that code changes what it draws, so every reference
# built before reads as stale.
SCENE_CODE_VERSION = 1


@dataclass(frozen=True)
class PartialCredit:
    max_failing_fraction: float
    fraction: float  # of the scene's points


@dataclass(frozen=True)
class MeshSpec:
    kind: str  # uv_sphere | torus | cube | box | obj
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
        if self.kind == "box":
            return meshes.box(p.get("size", 1.0))
        assert self.file is not None  # kind obj: the YAML's file
        return meshes.load_obj(self.file)

    def describe(self) -> str:
        if self.kind == "obj":
            assert self.file is not None  # kind obj: the YAML's file
            return f"model {self.file.name}"
        p = dict(self.params)
        if self.kind == "uv_sphere":
            return f"UV sphere {int(p.get('stacks', 32))}x{int(p.get('slices', 64))}"
        if self.kind == "torus":
            return "torus"
        if self.kind == "box":
            return "cube with flat faces"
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
    lighting_model: str | None  # names the oracle's formula (grader.lighting); None: the solution alone decides
    name: str
    tests: str  # one sentence: what this scene shows ("" when the instructor wrote none)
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
    interface: Interface
    values: tuple = ()  # ((name, value), ...): the scene's own `uniforms:`
    textures: tuple = ()  # ((name, grader.textures.Texture), ...): the assignment's, overridden by the scene's
    line: int = 0  # where the scene starts in its YAML file
    # an animation: the scene lists its frames (each a Scene with ``frame`` set); a frame knows its place
    frames: tuple = ()
    frames_to_pass: float = 1.0  # the fraction of the frames that must pass for the scene to pass
    frame: int | None = None
    frame_count: int = 1
    frame_time: float = 0.0  # seconds, the frame.time value
    # a frame of a ``light_orbit:`` animation: the orbit as declared (centre, radius, height, start,
    # turns, light), which placed lights[light]; what identifies the frame instead of the computed position
    orbit: tuple = ()
    # ((option, value), ...): the lighting model's options as the YAML gives them (``lighting_model: {name: ...,
    # tone_map: reinhard}``; grader.lighting reads and checks them), () for a model named alone
    lighting_options: tuple = ()

    @property
    def label(self) -> str:
        """What names this render in files and manifests: the scene's name, ``name@k`` for frame k."""
        return self.name if self.frame is None else f"{self.name}@{self.frame}"

    @property
    def renders(self) -> tuple:
        """The scenes that are drawn: the frames of an animation, or the scene itself."""
        return self.frames or (self,)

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

    def uniform_value(self, decl, element: int | None = None, projection_matrix=None) -> np.ndarray:
        """One declaration's value (element ``element`` of a ``[i]`` declaration), as uploaded."""
        ref = decl.value
        what = f"uniform {decl.name}"
        view = self.view_matrix
        raw: object  # a YAML value or an array: coerce() makes it the declared type
        if ref.kind == "scene" and ref.field.startswith("frame."):
            raw = {"frame.index": self.frame or 0, "frame.count": self.frame_count,
                   "frame.time": self.frame_time}[ref.field]
        elif ref.kind == "scene":
            raw = scene_value(ref.field, self.model_matrix, view,
                              self.projection_matrix if projection_matrix is None else projection_matrix,
                              self.camera.eye, len(self.lights))
        elif ref.kind == "light":
            k = 0 if ref.index is None else (element if ref.index == "i" else ref.index)
            assert k is not None  # an [i] declaration is read element by element
            if k < len(self.lights):
                fields = self.lights[k].fields()
            else:  # an array slot past num_lights
                fields = dict(self.interface.unused_light or {})
            try:
                raw = light_field_value(fields, ref.field, view)
            except KeyError:
                if k < len(self.lights):
                    raise InterfaceError(f"{what}: light {k} has no field {ref.light_field!r}") from None
                raw = np.zeros(decl.type.shape or ())  # an unused slot the instructor left unset
        elif ref.kind == "material":
            fields = self.material.fields()
            if ref.field not in fields:
                raise InterfaceError(f"{what}: the material has no field {ref.field!r}")
            raw = fields[ref.field]
        elif ref.kind == "uniform":
            values = dict(self.values)
            if ref.field not in values:
                raise InterfaceError(f"{what}: the scene sets no uniforms.{ref.field}")
            raw = values[ref.field]
        else:
            raise InterfaceError(f"{what}: textures are bound, not uploaded")
        return coerce(raw, decl.type, what)

    def uniforms(self, projection_matrix=None) -> dict:
        """GLSL uniform name -> value (float64 or int64 arrays), exactly as uploaded.

        Array uniforms hold every element (the renderer writes as many as the compiler
        kept); ``projection_matrix`` overrides the camera's (a jittered one: robustness).
        """
        out = {}
        for u in self.interface.uniforms:
            d = u.decl
            if d.type.base == "sampler":
                continue
            if d.count and not d.expands:
                out[u.name] = np.stack([self.uniform_value(d, k, projection_matrix) for k in range(d.count)])
            else:
                out[u.name] = self.uniform_value(d, u.element, projection_matrix)
        return out

    def canonical(self) -> dict:
        """Everything that decides the reference image, as declared, as JSON-able data (for hashing).

        The YAML's values after defaults, the mesh's and textures' file digests, and
        :data:`SCENE_CODE_VERSION`: never a computed uniform or matrix, whose last bits depend on
        the CPU kernels numpy's BLAS picks (a -7.96e-17 on one machine is 0.0 on another), so a
        reference built on one machine is current on every other."""
        lights = [light.fields() for light in self.lights]
        if self.orbit:  # the orbited light's position is the orbit's, at this frame
            *orbit, index = self.orbit
            lights[index] = {**lights[index], "position": {"orbit": orbit, "w": self.lights[index].position[3]}}
        t = self.transform
        return {
            "code": SCENE_CODE_VERSION,
            "lighting_model": self.lighting_model,
            **({"lighting_options": dict(self.lighting_options)} if self.lighting_options else {}),
            "mesh": self.mesh.key(),
            "model": {"translate": t.translate, "rotate": t.rotate, "scale": t.scale},
            "camera": dataclasses.asdict(self.camera),
            "lights": lights,
            "material": self.material.fields(),
            "uniforms": dict(self.values),
            "frame": None if self.frame is None else [self.frame, self.frame_count, self.frame_time],
            "resolution": list(self.resolution),
            "msaa": self.msaa,
            "background": list(self.background),
            "interface": self.interface.canonical(),
            **({"textures": {name: t.canonical() for name, t in self.textures}} if self.textures else {}),
        }

    def texture_bindings(self) -> list:
        """[(sampler uniform, texture name, Texture)] in declaration order: what the renderer binds."""
        textures = dict(self.textures)
        return [(u.name, u.decl.value.field, textures[u.decl.value.field]) for u in self.interface.uniforms
                if u.type.base == "sampler"]

    @cached_property
    def render_hash(self) -> str:
        if self.frames:  # an animation is its frames
            return hashlib.sha256(json.dumps([f.render_hash for f in self.frames]).encode()).hexdigest()
        return hashlib.sha256(json.dumps(self.canonical(), sort_keys=True).encode()).hexdigest()


@dataclass(frozen=True)
class Variant:
    """An accepted variant of the model solution: ``reference/solutions/<assignment>/variants/<name>/``
    holds its shader.frag (and its shader.vert, else the model's is used)."""

    name: str
    description: str  # plain words for the handout: what this variant does differently


MODEL = "model"  # the name the result gives the model solution where an assignment has variants


def variant_names(assignment) -> tuple:
    """The accepted variants' names, in the YAML's order (the model solution, None, not among them)."""
    return tuple(v.name for v in assignment.variants)


@dataclass(frozen=True)
class Assignment:
    name: str
    title: str
    lighting_model: str | None
    summary: str
    scenes: tuple
    path: Path
    interface: Interface
    strict: bool = False  # portability warnings (grader/portability.py) fail the assignment
    # accepted variants of the model solution: each its own solution and reference images; a scene
    # passes when the render matches the model's or any variant's (docs/assignments.md, "Accepted variants")
    variants: tuple = ()
    lighting_options: tuple = ()  # ((option, value), ...): the lighting model's options (Scene.lighting_options)

    def variant(self, name: str) -> "Variant":
        for v in self.variants:
            if v.name == name:
                return v
        raise KeyError(name)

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

_TOP_KEYS = {"assignment", "title", "lighting_model", "summary", "order", "interface", "textures", "defaults",
             "scenes", "strict", "design", "variants"}  # strict: grader/portability.py; design: grader/design/ranges.py
_SCENE_KEYS = {"name", "tests", "mesh", "model", "camera", "light", "lights", "material", "uniforms", "textures",
               "resolution", "points", "thresholds", "partial_credit", "hidden", "msaa", "background", "frames"}
# what a frame's override may change (the rest is the scene's: its name, points, pass rule, size)
_FRAME_KEYS = {"mesh", "model", "camera", "light", "lights", "material", "uniforms", "textures", "background"}
MAX_FRAMES = 64
_TEXTURE_PARAMS = {"size", "cells", "colors", "height", "direction"}
_EXAMPLE_INTERFACE = ("e.g. interface: {glsl: [\"330 core\"], attributes: {position: position, normal: normal}, "
                      "uniforms: {model_matrix: {type: mat4, value: model_matrix}, ...}} (docs/assignments.md)")


def _field_value(c, v, where, line):
    """A light's or material's own field: a number or a list of numbers."""
    if isinstance(v, list):
        if not 1 <= len(v) <= 16:
            c.fail(where, line, f"expected 1 to 16 numbers, got {len(v)}")
        return tuple(float(_number(c, x, f"{where}[{i}]", line)) for i, x in enumerate(v))
    return float(_number(c, v, where, line))


def _uniform_value(c, v, where, line):
    """A scene's ``uniforms:`` value: a number, true/false, or a (nested) list of numbers."""
    if isinstance(v, bool):
        return v
    if isinstance(v, list):
        flat = [x for row in v for x in (row if isinstance(row, list) else [row])]
        if not 1 <= len(flat) <= 16 or any(isinstance(row, list) and len(row) != len(v[0]) for row in v):
            c.fail(where, line, f"expected a number or a list of up to 16 numbers, got {v!r}")
        nums = [_number(c, x, where, line) for x in flat]
        rows = [len(row) for row in v if isinstance(row, list)]
        return tuple(float(x) for x in nums) if not rows else tuple(
            tuple(float(x) for x in row) for row in v)
    return _number(c, v, where, line)


def _read_interface(c, v, where, line) -> Interface:
    mapping(c, v, where, line)
    c.no_unknown(v, {"glsl", "attributes", "uniforms", "unused_light"}, where)
    versions = c.get(v, "glsl", where, lambda c_, x, w, ln: x, ["330 core"])
    if not isinstance(versions, list) or not versions:
        c.fail(f"{where}.glsl", c.line_of(v, "glsl"), 'expected a list of version lines, e.g. ["330 core"]')
    glsl = []
    for x in versions:
        try:
            glsl.append(normalise_version(x))
        except InterfaceError as exc:
            c.fail(f"{where}.glsl", c.line_of(v, "glsl"), str(exc))

    attributes = []
    raw = c.get(v, "attributes", where, mapping)
    for name, stream in raw.items():
        ln = c.line_of(raw, name)
        if not isinstance(name, str) or not name.isidentifier() or name.startswith("gl_"):
            c.fail(f"{where}.attributes", ln, f"{name!r} is not a GLSL attribute name")
        if stream not in STREAMS:
            c.fail(f"{where}.attributes.{name}", ln, f"unknown mesh stream {stream!r} (one of {', '.join(STREAMS)})")
        attributes.append((name, stream))
    if "position" not in {s for _, s in attributes}:
        c.fail(f"{where}.attributes", getattr(raw, "line", line), "no attribute takes the position stream")

    declarations, names = [], set()
    raw = c.get(v, "uniforms", where, mapping)
    for name, spec in raw.items():
        ln = c.line_of(raw, name)
        w = f"{where}.uniforms.{name}"
        try:
            check_name(name)
        except InterfaceError as exc:
            c.fail(f"{where}.uniforms", ln, str(exc))
        mapping(c, spec, w, ln)
        c.no_unknown(spec, {"type", "value", "count", "doc"}, w)
        try:
            gtype, n = parse_type(c.get(spec, "type", w, text, line=ln))
            value = parse_value(c.get(spec, "value", w, text, line=ln))
        except InterfaceError as exc:
            c.fail(w, ln, str(exc))
        count = c.get(spec, "count", w, integer(1, MAX_COUNT), 0)
        if n and count and n != count:
            c.fail(w, ln, f"type says {n} elements, count says {count}")
        count = n or count
        if name.count("[i]") > 1:
            c.fail(w, ln, "at most one [i] in a name")
        if ("[i]" in name or value.index == "i") and not count:
            c.fail(w, ln, "a name or value with [i] needs 'count: N' (the array's size)")
        if count and value.index != "i":
            c.fail(w, ln, "an array's value depends on i: lights[i].FIELD")
        if (gtype.base == "sampler") != (value.kind == "texture"):
            c.fail(w, ln, "a sampler2D or samplerCube takes textures.NAME, and only a sampler does")
        if gtype.base == "sampler" and count:
            c.fail(w, ln, "arrays of samplers are not supported: declare one sampler per texture")
        decl = UniformDecl(name, gtype, value, count, c.get(spec, "doc", w, text, ""), ln)
        for element in decl.element_names():
            if element in names:
                c.fail(w, ln, f"uniform {element} is declared twice")
            names.add(element)
        declarations.append(decl)
    unused = None
    if "unused_light" in v:
        uw = f"{where}.unused_light"
        light = _read_light(c, v["unused_light"], uw, c.line_of(v, "unused_light"), allowed=None, required=())
        unused = light.fields()
    return Interface(tuple(glsl), tuple(attributes), tuple(declarations), unused)


def _read_texture(c, v, where, line, base: Path) -> Texture:
    from .textures import (CUBE_FACES, FILTERS, MAX_TEXTURE_SIZE, PROCEDURAL_2D, PROCEDURAL_CUBE, WRAPS,
                           TextureError, procedural, read_png)

    mapping(c, v, where, line)
    c.no_unknown(v, {"file", "procedural", "cube", "wrap", "filter", "mipmaps", "srgb"} | _TEXTURE_PARAMS, where)
    sources = [k for k in ("file", "procedural", "cube") if k in v]
    if len(sources) != 1:
        c.fail(where, getattr(v, "line", line), "give one of 'file:' (a PNG), 'procedural:' or 'cube:' (six faces)")
    wrap = c.get(v, "wrap", where, text, "repeat")
    filt = c.get(v, "filter", where, text, "linear")
    if wrap not in WRAPS:
        c.fail(f"{where}.wrap", c.line_of(v, "wrap"), f"one of {', '.join(WRAPS)}")
    if filt not in FILTERS:
        c.fail(f"{where}.filter", c.line_of(v, "filter"), f"one of {', '.join(FILTERS)}")
    settings = dict(wrap=wrap, filter=filt, mipmaps=c.get(v, "mipmaps", where, boolean, False),
                    srgb=c.get(v, "srgb", where, boolean, False))

    digests = []  # of the PNG files read, in order: the texture's declared identity

    def png(rel, w, ln):
        path = (base / rel).resolve()
        if not path.is_file():
            c.fail(w, ln, f"no such image file {rel!r}")
        try:
            pixels = read_png(path)
        except TextureError as exc:
            c.fail(w, ln, str(exc))
        digests.append(hashlib.sha256(path.read_bytes()).hexdigest())
        return pixels

    if "file" in v:
        rel = c.get(v, "file", where, text)
        return Texture("2d", png(rel, f"{where}.file", c.line_of(v, "file")), source=f"file {rel}",
                       declared="png:" + digests[0], **settings)
    if "cube" in v:
        faces = c.get(v, "cube", where, mapping)
        c.no_unknown(faces, set(CUBE_FACES), f"{where}.cube")
        missing = [f for f in CUBE_FACES if f not in faces]
        if missing:
            c.fail(f"{where}.cube", faces.line, f"missing faces {', '.join(missing)} (px nx py ny pz nz)")
        images = [png(c.get(faces, f, f"{where}.cube", text), f"{where}.cube.{f}", c.line_of(faces, f))
                  for f in CUBE_FACES]
        if len({im.shape for im in images}) != 1 or images[0].shape[0] != images[0].shape[1]:
            c.fail(f"{where}.cube", faces.line, "the six faces are square images of one size")
        return Texture("cube", np.stack(images), source="cube map of six files",
                       declared="cube:" + ",".join(digests), **settings)
    kind = c.get(v, "procedural", where, text)
    if kind not in PROCEDURAL_2D + PROCEDURAL_CUBE:
        c.fail(f"{where}.procedural", c.line_of(v, "procedural"),
               f"one of {', '.join(PROCEDURAL_2D + PROCEDURAL_CUBE)}")
    params = {}
    if "size" in v:
        if kind == "sky":
            params["size"] = c.get(v, "size", where, integer(1, MAX_TEXTURE_SIZE))
        else:
            params["size"] = c.get(v, "size", where, vec((2,), 1, MAX_TEXTURE_SIZE))
    if "cells" in v:
        params["cells"] = c.get(v, "cells", where, integer(1, 1024))
    if "height" in v:
        params["height"] = c.get(v, "height", where, num(0, 100))
    if "direction" in v:
        params["direction"] = c.get(v, "direction", where, text)
        if params["direction"] not in ("u", "v"):
            c.fail(f"{where}.direction", c.line_of(v, "direction"), "u or v")
    if "colors" in v:
        raw = v["colors"]
        if not isinstance(raw, list) or len(raw) < (2 if kind != "ramp" else 1):
            c.fail(f"{where}.colors", c.line_of(v, "colors"), "expected a list of colours ([r, g, b], 0 to 1)")
        params["colors"] = [vec((3, 4), 0, 1)(c, x, f"{where}.colors[{i}]", c.line_of(v, "colors"))
                            for i, x in enumerate(raw)]
    elif kind == "ramp":
        c.fail(where, getattr(v, "line", line), "a ramp needs 'colors:' (one per band)")
    extra = set(params) - {"size", "cells", "colors", "height", "direction"}
    allowed = {"checker": {"size", "cells", "colors"}, "ramp": {"size", "colors"},
               "gradient": {"size", "colors", "direction"}, "bumps": {"size", "cells", "height"},
               "sky": {"size"}}[kind]
    for key in set(params) - allowed or extra:
        c.fail(f"{where}.{key}", c.line_of(v, key), f"a {kind} texture takes {', '.join(sorted(allowed))}")
    return Texture("cube" if kind in PROCEDURAL_CUBE else "2d", procedural(kind, params),
                   source=f"procedural {kind}",
                   declared="procedural:" + json.dumps([kind, params], sort_keys=True), **settings)


def _read_textures(c, v, where, line, base: Path, inherited: tuple = ()) -> tuple:
    """``textures:`` of the assignment or a scene: {name: spec}; a scene's override the assignment's by name."""
    mapping(c, v, where, line)
    out = dict(inherited)
    for name, spec in v.items():
        if not isinstance(name, str) or not name.isidentifier():
            c.fail(where, c.line_of(v, name), f"{name!r}: texture names are words (letters, digits, _)")
        out[name] = _read_texture(c, spec, f"{where}.{name}", c.line_of(v, name), base)
    return tuple(sorted(out.items()))


def _reader_of(interface: Interface, kind: str, field: str) -> str:
    for d in interface.declarations:
        if d.value.kind == kind and (d.value.light_field if kind == "light" else d.value.field) == field:
            return f"uniform {d.name} reads {d.value.text}"
    return "the lighting model needs it"


def _read_light(c, v, where, line, allowed, required, interface=None):
    """``allowed`` None: any field (the interface's unused_light); ``required``: fields every light gives."""
    mapping(c, v, where, line)
    if allowed is not None:
        c.no_unknown(v, allowed, where)
    pos = c.get(v, "position", where, vec((4,)))
    if pos[3] not in (0.0, 1.0):
        c.fail(f"{where}.position", c.line_of(v, "position"), "w must be 0 (directional) or 1 (point)")
    if pos[3] == 0.0 and not any(pos[:3]) and allowed is not None:
        c.fail(f"{where}.position", c.line_of(v, "position"), "a directional light needs a non-zero direction")
    for field in required:
        if field not in v:
            c.fail(where, getattr(v, "line", line),
                   f"missing required key '{field}' ({_reader_of(interface, 'light', field)})")
    colours = {k: c.get(v, k, where, color) if k in v else None for k in ("Ia", "Id", "Is")}
    extra = tuple(sorted((k, c.get(v, k, where, _field_value)) for k in v if k not in ("position", "Ia", "Id", "Is")))
    return Light(pos, colours["Ia"], colours["Id"], colours["Is"], extra)


def _read_material(c, v, where, line, allowed, required, interface):
    mapping(c, v, where, line)
    c.no_unknown(v, allowed, where)
    for field in required:
        if field not in v:
            c.fail(where, getattr(v, "line", line),
                   f"missing required key '{field}' ({_reader_of(interface, 'material', field)})")
    colours = {k: c.get(v, k, where, color) if k in v else None for k in ("Ka", "Kd", "Ks")}
    shininess = c.get(v, "shininess", where, num(0, 1e6)) if "shininess" in v else None
    extra = tuple(sorted((k, c.get(v, k, where, _field_value)) for k in v
                         if k not in ("Ka", "Kd", "Ks", "shininess")))
    return Material(colours["Ka"], colours["Kd"], colours["Ks"], shininess, extra)


def _read_mesh(c, v, where, line, base: Path):
    mapping(c, v, where, line)
    kind = c.get(v, "kind", where, text)
    allowed = {"uv_sphere": {"stacks", "slices", "radius"},
               "torus": {"major_radius", "minor_radius", "major_segments", "minor_segments"},
               "cube": {"size"}, "box": {"size"}, "obj": {"file"}}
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


@dataclass(frozen=True)
class _Needs:
    """What every scene of an assignment must give, from its interface and its lighting model."""

    interface: Interface
    model: LightingModel | None
    light_fields: tuple
    material_fields: tuple
    uniforms: tuple
    lights: bool  # scenes carry lights
    max_lights: int
    lighting_options: tuple = ()

    @classmethod
    def of(cls, interface: Interface, model) -> "_Needs":
        light_fields = set(interface.reads("light")) | set(model.light_fields if model else ())
        material = set(interface.reads("material")) | set(model.material_fields if model else ())
        uniforms = set(interface.reads("uniform")) | set(model.scene_uniforms if model else ())
        reads_lights = bool(interface.reads("light")) or model is not None or any(
            d.value.kind == "scene" and d.value.field == "num_lights" for d in interface.declarations)
        return cls(interface, model, tuple(sorted(light_fields - {"position"})), tuple(sorted(material)),
                   tuple(sorted(uniforms)), reads_lights, interface.light_slots())


def _read_frames(c, raw, where, needs: _Needs, base: Path, assignment: str, textures: tuple) -> Scene:
    """An animated scene: ``frames: {count, pass, time_step, light_orbit, overrides}`` → the scene with its frames."""
    if isinstance(raw.get("name"), str) and raw["name"].replace("_", "").isalnum():
        where = f"scenes[{raw['name']}]"  # errors name the scene, as a still scene's do
    spec = c.get(raw, "frames", where, mapping)
    fw = f"{where}.frames"
    c.no_unknown(spec, {"count", "pass", "time_step", "light_orbit", "overrides"}, fw)
    count = c.get(spec, "count", fw, integer(2, MAX_FRAMES))
    rule = spec.get("pass", "all")
    if rule == "all":
        to_pass = 1.0
    else:
        to_pass = c.get(spec, "pass", fw, num(1e-9, 1))
    step = c.get(spec, "time_step", fw, num(1e-9, 1e6), 1.0 / count)
    overrides = c.get(spec, "overrides", fw, lambda c_, v, w_, ln: v, None)
    if overrides is not None and (not isinstance(overrides, list) or len(overrides) != count):
        c.fail(f"{fw}.overrides", c.line_of(spec, "overrides"), f"expected a list of {count} frames (one mapping each)")
    orbit = None
    if "light_orbit" in spec:
        o = c.get(spec, "light_orbit", fw, mapping)
        ow = f"{fw}.light_orbit"
        c.no_unknown(o, {"centre", "radius", "height", "start", "turns", "light"}, ow)
        orbit = (c.get(o, "centre", ow, vec((3,)), (0.0, 0.0, 0.0)), c.get(o, "radius", ow, num(1e-6, 1e6)),
                 c.get(o, "height", ow, num(-1e6, 1e6), 0.0), c.get(o, "start", ow, num(-3600, 3600), 0.0),
                 c.get(o, "turns", ow, num(-100, 100), 1.0), c.get(o, "light", ow, integer(0, MAX_COUNT), 0),
                 o.line)
    if orbit is None and overrides is None:
        c.fail(fw, c.line_of(raw, "frames"), "an animation moves something: give 'light_orbit:' or 'overrides:' "
                                             "(one per frame)")
    base_raw = _Map({k: v for k, v in raw.items() if k != "frames"})
    base_raw.line, base_raw.key_lines = raw.line, raw.key_lines
    frames = []
    for k in range(count):
        frame_raw = base_raw
        if overrides is not None:
            over = overrides[k]
            mapping(c, over, f"{fw}.overrides[{k}]", getattr(over, "line", 0) or c.line_of(spec, "overrides"))
            c.no_unknown(over, _FRAME_KEYS, f"{fw}.overrides[{k}]")
            if "light" in over and "lights" in base_raw or "lights" in over and "light" in base_raw:
                c.fail(f"{fw}.overrides[{k}]", over.line, "use the scene's own key ('light' or 'lights')")
            frame_raw = _deep_merge(copy.deepcopy(base_raw), over)
        scene = _read_scene(c, frame_raw, where, needs, base, assignment, textures,
                            frame=(k, count, k * step))
        if orbit is not None:
            centre, radius, height, start, turns, index, line = orbit
            if index >= len(scene.lights):
                c.fail(f"{fw}.light_orbit.light", line, f"the scene has {len(scene.lights)} light(s)")
            angle = math.radians(start + 360.0 * turns * k / count)
            li = scene.lights[index]
            offset = (radius * math.sin(angle), height, radius * math.cos(angle))
            position = tuple(float(x) for x in (np.add(centre, offset) if not li.is_directional else offset)) + \
                (li.position[3],)
            lights = list(scene.lights)
            lights[index] = dataclasses.replace(li, position=position)
            scene = dataclasses.replace(scene, lights=tuple(lights),
                                        orbit=(centre, radius, height, start, turns, index))
            _check_values(c, frame_raw, where, scene)
        frames.append(scene)
    return dataclasses.replace(frames[0], frame=None, frames=tuple(frames), frames_to_pass=to_pass,
                               frame_count=count, frame_time=0.0)


def _read_scene(c, raw, where, needs: _Needs, base: Path, assignment: str, textures: tuple = (),
                frame=None) -> Scene:
    if "frames" in raw and frame is None:
        return _read_frames(c, raw, where, needs, base, assignment, textures)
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

    interface = needs.interface
    light_keys = {"position", *needs.light_fields}
    lights: tuple[Light, ...] = ()
    if "light" in raw and "lights" in raw:
        c.fail(where, c.line_of(raw, "lights"), "give 'light:' (one) or 'lights:' (a list), not both")
    if not needs.lights and ("light" in raw or "lights" in raw):
        key = "light" if "light" in raw else "lights"
        c.fail(f"{where}.{key}", c.line_of(raw, key), "no uniform of the interface reads a light")
    if "lights" in raw:
        raw_lights = raw["lights"]
        ln = c.line_of(raw, "lights")
        if not isinstance(raw_lights, list) or not 1 <= len(raw_lights) <= needs.max_lights:
            c.fail(f"{where}.lights", ln, f"expected a list of 1 to {needs.max_lights} lights"
                                          f"{' (the size of the interface light arrays)' if needs.max_lights > 1 else ''}")
        lights = tuple(_read_light(c, li, f"{where}.lights[{i}]", ln, light_keys, needs.light_fields, interface)
                       for i, li in enumerate(raw_lights))
    elif "light" in raw:
        lights = (_read_light(c, raw["light"], f"{where}.light", c.line_of(raw, "light"), light_keys,
                              needs.light_fields, interface),)
    elif needs.lights:
        c.fail(where, raw.line, "missing required key 'light' (or 'lights:', a list)")

    mat_allowed = set(needs.material_fields)
    if "material" in raw or needs.material_fields:
        material = _read_material(c, c.get(raw, "material", where, mapping), f"{where}.material",
                                  c.line_of(raw, "material"), mat_allowed, needs.material_fields, interface)
    else:
        material = Material()

    values: tuple[tuple[str, object], ...] = ()
    if "uniforms" in raw or needs.uniforms:
        u = c.get(raw, "uniforms", where, mapping)
        uw = f"{where}.uniforms"
        c.no_unknown(u, set(needs.uniforms), uw)
        for key in needs.uniforms:
            if key not in u:
                c.fail(uw, u.line, f"missing required key '{key}' ({_reader_of(interface, 'uniform', key)})")
        values = tuple(sorted((k, c.get(u, k, uw, _uniform_value)) for k in u))

    if "textures" in raw:
        textures = _read_textures(c, raw["textures"], f"{where}.textures", c.line_of(raw, "textures"), base, textures)

    th = c.get(raw, "thresholds", where, mapping, None)
    thresholds = DEFAULT_THRESHOLDS
    if th is not None:
        tw = f"{where}.thresholds"
        c.no_unknown(th, {"tolerance", "shift_radius", "max_failing_fraction", "min_ssim"}, tw)
        d = DEFAULT_THRESHOLDS
        thresholds = Thresholds(c.get(th, "tolerance", tw, num(0, 255), d.tolerance),
                                c.get(th, "shift_radius", tw, integer(0, 8), d.shift_radius),
                                c.get(th, "max_failing_fraction", tw, num(0, 1), d.max_failing_fraction),
                                c.get(th, "min_ssim", tw, num(-1, 1), d.min_ssim))
    partial = None
    if raw.get("partial_credit") is not None:
        pc = c.get(raw, "partial_credit", where, mapping)
        pw = f"{where}.partial_credit"
        c.no_unknown(pc, {"max_failing_fraction", "fraction"}, pw)
        partial = PartialCredit(c.get(pc, "max_failing_fraction", pw, num(0, 1)), c.get(pc, "fraction", pw, num(0, 1)))
    res = c.get(raw, "resolution", where, vec((2,), 8, 4096), DEFAULT_RESOLUTION)
    msaa = c.get(raw, "msaa", where, integer(0, 16), 0)
    if msaa not in (0, 2, 4):
        c.fail(f"{where}.msaa", c.line_of(raw, "msaa"), "msaa is 0 (off), 2 or 4")
    scene = Scene(
        assignment=assignment, lighting_model=needs.model.name if needs.model else None,
        lighting_options=needs.lighting_options, name=name,
        tests=c.get(raw, "tests", where, text, ""),
        mesh=c.get(raw, "mesh", where, lambda c_, v, w_, ln: _read_mesh(c_, v, w_, ln, base)),
        transform=transform, camera=camera, lights=lights, material=material,
        resolution=(int(res[0]), int(res[1])), points=c.get(raw, "points", where, num(0, 1000), 1.0),
        thresholds=thresholds, partial=partial, hidden=c.get(raw, "hidden", where, boolean, False), msaa=msaa,
        background=c.get(raw, "background", where, vec((3,), 0, 1), (0.0, 0.0, 0.0)), interface=interface,
        values=values, textures=textures, line=raw.line,
        **({"frame": frame[0], "frame_count": frame[1], "frame_time": frame[2]} if frame else {}),
    )
    _check_values(c, raw, where, scene)
    return scene


def _check_values(c: _Checker, raw, where, scene: Scene) -> None:
    """Every uniform evaluates to its declared type in this scene; else file:line of the value's source."""
    textures = dict(scene.textures)
    for u in scene.interface.uniforms:
        d = u.decl
        if d.type.base == "sampler":
            t = textures.get(d.value.field)
            want = "cube" if d.type.name == "samplerCube" else "2d"
            line = c.line_of(raw, "textures") if "textures" in raw else raw.line
            if t is None:
                c.fail(where, line, f"uniform {d.name} reads textures.{d.value.field}, which neither the assignment's "
                                    f"nor this scene's 'textures:' declares")
            if t.kind != want:
                c.fail(where, line, f"uniform {d.name} is a {d.type.name}; textures.{d.value.field} is "
                                    f"{'a cube map' if t.kind == 'cube' else 'a 2D texture'}")
            continue
        key = {"light": "lights" if "lights" in raw else "light", "material": "material",
               "uniform": "uniforms"}.get(d.value.kind)
        line = c.line_of(raw, key) if key and key in raw else raw.line
        if d.value.kind == "uniform" and isinstance(raw.get("uniforms"), _Map):
            line = c.line_of(raw["uniforms"], d.value.field)
        try:
            for k in (range(d.count) if d.count and not d.expands else [u.element]):
                scene.uniform_value(d, k)
        except InterfaceError as exc:
            c.fail(f"{where}.{key}" if key else where, line, str(exc))


_ORDER_RE = None


def _order_of(path: Path) -> int:
    """The optional top-level ``order:`` of an assignment file, read without parsing it (for listings)."""
    import re

    global _ORDER_RE
    if _ORDER_RE is None:
        _ORDER_RE = re.compile(r"^order:\s*(-?\d+)\s*(#.*)?$", re.M)
    try:
        m = _ORDER_RE.search(path.read_text(encoding="utf-8", errors="replace"))
    except OSError:
        return 0
    return int(m.group(1)) if m else 0


def parse_assignment(path: Path, content: str | None = None) -> Assignment:
    """Read and validate one assignment YAML file; ``content``: that file's text as given (grader design's
    candidate scenes), its relative paths still read from the file's folder."""
    from .lighting import MODELS

    path = Path(path)
    c = _Checker(path)
    doc = load_yaml(path, content)
    if not isinstance(doc, _Map):  # the loader builds every mapping as a _Map
        raise SceneError(f"{path}:1: expected a mapping at the top level")
    c.no_unknown(doc, _TOP_KEYS, "")
    name = c.get(doc, "assignment", "", text)
    # a model's name, or a mapping {name: MODEL, OPTION: value, ...} for a model with options (grader.lighting)
    raw_model = doc.get("lighting_model")
    model_line = c.line_of(doc, "lighting_model")
    model_name = (c.get(raw_model, "name", "lighting_model", text, line=model_line) if isinstance(raw_model, dict)
                  else c.get(doc, "lighting_model", "", text, None))
    if model_name is not None and model_name not in MODELS:
        c.fail("lighting_model", model_line,
               f"one of {', '.join(MODELS)}, or leave it out (the reference solution alone then decides)")
    options: tuple = ()
    if isinstance(raw_model, dict):
        try:
            options = MODELS[model_name].read_options({k: v for k, v in raw_model.items() if k != "name"})
        except ValueError as exc:
            c.fail("lighting_model", model_line, str(exc))
    c.get(doc, "order", "", integer(-10000, 10000), 0)
    if "interface" not in doc:
        c.fail("top level", doc.line, f"missing required key 'interface': the GLSL names the grader binds, "
                                      f"{_EXAMPLE_INTERFACE}")
    interface = c.get(doc, "interface", "", _read_interface)
    needs = dataclasses.replace(_Needs.of(interface, MODELS.get(model_name)), lighting_options=options)
    textures = _read_textures(c, doc["textures"], "textures", c.line_of(doc, "textures"), path.parent) \
        if "textures" in doc else ()
    defaults = c.get(doc, "defaults", "", mapping, _Map())
    if "design" in doc:  # grader design's search ranges: checked here, so a typo fails every verb
        from .design.ranges import read_ranges

        read_ranges(c, doc["design"], c.line_of(doc, "design"), path.parent)
    variants = _read_variants(c, doc["variants"], c.line_of(doc, "variants")) if "variants" in doc else ()
    raw_scenes = doc.get("scenes")
    if not isinstance(raw_scenes, list) or not raw_scenes:
        c.fail("scenes", c.line_of(doc, "scenes") or 1, "expected a non-empty list of scenes")
    scenes, seen = [], set()
    for i, raw in enumerate(raw_scenes):
        if not isinstance(raw, _Map):
            c.fail(f"scenes[{i}]", c.line_of(doc, "scenes"), "each scene is a mapping")
        merged = _deep_merge(copy.deepcopy(defaults), raw)
        scene = _read_scene(c, merged, f"scenes[{i}]", needs, path.parent, name, textures)
        if scene.name in seen:
            c.fail(f"scenes[{i}].name", raw.line, f"duplicate scene name {scene.name!r}")
        seen.add(scene.name)
        scenes.append(scene)
    return Assignment(name, c.get(doc, "title", "", text), model_name, c.get(doc, "summary", "", text, ""),
                      tuple(scenes), path, interface, strict=c.get(doc, "strict", "", boolean, False),
                      variants=variants, lighting_options=options)


_VARIANT_NAME = re.compile(r"^[a-z][a-z0-9_]{0,39}$")


def _read_variants(c, raw, line) -> tuple:
    """``variants: {NAME: DESCRIPTION}`` (or ``NAME: {description: ...}``) → (Variant, ...)."""
    if not isinstance(raw, dict) or not raw:
        c.fail("variants", line, "expected a mapping of variant names to their descriptions, e.g. "
                                 "'gated_specular: the specular term is zeroed where l·n <= 0'")
    out = []
    for name, spec in raw.items():
        where, at = f"variants.{name}", c.line_of(raw, name)
        if not isinstance(name, str) or not _VARIANT_NAME.match(name) or name == MODEL:
            c.fail("variants", at, f"{name!r} is not a variant name: lower-case letters, digits and _, starting "
                                   f"with a letter (the folder reference/solutions/<assignment>/variants/NAME/), "
                                   f"and not '{MODEL}' (the model solution's name)")
        if isinstance(spec, dict):
            c.no_unknown(spec, {"description"}, where)
            description = c.get(spec, "description", where, text)
        else:
            description = text(c, spec, where, at)
        out.append(Variant(name, description))
    return tuple(out)


def assignment_names(directory: Path = ASSIGNMENTS_DIR) -> list[str]:
    """Assignment names by each file's ``order:`` (0 where it has none), then by name."""
    paths = sorted(Path(directory).glob("*.yaml"))
    return [p.stem for p in sorted(paths, key=lambda p: (_order_of(p), p.stem))]


def load_assignment(name: str, directory: Path = ASSIGNMENTS_DIR) -> Assignment:
    path = Path(directory) / f"{name}.yaml"
    if not path.is_file():
        raise SceneError(f"unknown assignment {name!r} (have: {', '.join(assignment_names(directory))})")
    a = parse_assignment(path)
    if a.name != name:
        raise SceneError(f"{path}:1: 'assignment: {a.name}' must match the file name '{name}'")
    return a


_LOADED: dict = {}  # (YAML path, mtime, size) -> Assignment


def loaded_assignment(name: str, directory: Path = ASSIGNMENTS_DIR) -> Assignment:
    """load_assignment(name, directory), parsed again only when its YAML file changed: a class, or a
    watch's every save (its grading and its report), grades the same assignment over and over
    (15-25 ms a parse for blinn_phong).
    Only the YAML file is watched: a mesh or texture it names that changes under an unchanged YAML
    is not read again, as a worker, which keeps its own parse (grader.jobs.assignment_for), does not."""
    path = Path(directory) / f"{name}.yaml"
    try:
        st = path.stat()
        key = (str(path.resolve()), st.st_mtime_ns, st.st_size)
    except OSError:
        return load_assignment(name, directory)  # says what is wrong
    if key not in _LOADED:
        if len(_LOADED) > 64:
            _LOADED.clear()
        _LOADED[key] = load_assignment(name, directory)
    return _LOADED[key]
