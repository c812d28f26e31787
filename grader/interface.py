"""The GLSL interface an assignment declares: accepted versions, vertex attributes, uniforms.

An assignment's ``interface:`` section says, in the course's own names, what the grader
binds and uploads (docs/assignments.md is the instructor's reference)::

    interface:
      glsl: ["300 es"]
      attributes: {a_position: position, a_normal: normal}
      uniforms:
        u_model: {type: mat4, value: model_matrix}
        u_light.position: {type: vec3, value: light.position_eye}
        light_position: {type: vec4, count: 8, value: "lights[i].position"}
        u_bands: {type: int, value: uniforms.bands}

A uniform's ``value`` is an expression over the scene (:data:`SCENE_VALUES`, ``light.F``,
``lights[i].F``, ``material.F``, ``uniforms.NAME``); ``count: N`` (or a ``type`` of
``vec4[8]``) makes it an array, or, where the name holds ``[i]`` (``u_lights[i].position``),
N separate uniforms. Nothing here knows a lighting model: the four lecture assignments
are data on this mechanism like any other course's.

Pure: the GL type enums below are constants from the GL 4.5 specification (table 7.3),
used by :mod:`grader.gl` to upload and by :mod:`grader.grading` to check a program.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class GLSLType:
    name: str
    gl_enum: int
    base: str  # float | int | uint | bool | sampler
    shape: tuple  # () scalar, (n,) vector, (n, n) matrix

    @property
    def components(self) -> int:
        return int(np.prod(self.shape)) if self.shape else 1


def _types():
    out = {}
    for name, enum, base, shape in (
            ("float", 0x1406, "float", ()), ("vec2", 0x8B50, "float", (2,)), ("vec3", 0x8B51, "float", (3,)),
            ("vec4", 0x8B52, "float", (4,)), ("int", 0x1404, "int", ()), ("ivec2", 0x8B53, "int", (2,)),
            ("ivec3", 0x8B54, "int", (3,)), ("ivec4", 0x8B55, "int", (4,)), ("uint", 0x1405, "uint", ()),
            ("uvec2", 0x8DC6, "uint", (2,)), ("uvec3", 0x8DC7, "uint", (3,)), ("uvec4", 0x8DC8, "uint", (4,)),
            ("bool", 0x8B56, "bool", ()), ("bvec2", 0x8B57, "bool", (2,)), ("bvec3", 0x8B58, "bool", (3,)),
            ("bvec4", 0x8B59, "bool", (4,)), ("mat2", 0x8B5A, "float", (2, 2)), ("mat3", 0x8B5B, "float", (3, 3)),
            ("mat4", 0x8B5C, "float", (4, 4)), ("sampler2D", 0x8B5E, "sampler", ()),
            ("samplerCube", 0x8B60, "sampler", ())):
        out[name] = GLSLType(name, enum, base, shape)
    return out


TYPES = _types()
TYPE_BY_ENUM = {t.gl_enum: t for t in TYPES.values()}
SAMPLER_TYPES = ("sampler2D", "samplerCube")


def type_name(gl_enum: int) -> str:
    """The GLSL spelling of a GL type enum (hex where it is none of ours, e.g. a double)."""
    t = TYPE_BY_ENUM.get(gl_enum)
    return t.name if t else {0x140A: "double"}.get(gl_enum, hex(gl_enum))


# Mesh streams an attribute can be bound to: components per vertex. ``color``: RGBA, each 0 to 1, from an
# OBJ file's ``v x y z r g b`` or the mesh's ``vertex_colors:`` (grader/meshes.py).
STREAMS = {"position": 3, "normal": 3, "texcoord": 2, "tangent": 4, "color": 4}
# GLSL attribute types that can take each stream (a vec3 stream into a vec4 gets w = 1).
STREAM_TYPES = {3: ("vec3", "vec4"), 2: ("vec2", "vec3", "vec4"), 4: ("vec4",)}
# a stream whose inputs differ from its size's: a colour may be read as vec3 (GL drops the alpha)
_STREAM_INPUTS = {"color": ("vec3", "vec4")}


def stream_types(stream: str) -> tuple:
    """The GLSL types a vertex input bound to ``stream`` may be declared as."""
    return _STREAM_INPUTS.get(stream, STREAM_TYPES[STREAMS[stream]])

# Values computed from the scene, by name, with what they hold (the handout's words).
SCENE_VALUES = {
    "model_matrix": ("mat4", "object → world; may scale non-uniformly, so normals need the inverse transpose"),
    "view_matrix": ("mat4", "world → eye; the camera is not on the z axis in every scene"),
    "projection_matrix": ("mat4", "eye → clip (perspective)"),
    "model_view_matrix": ("mat4", "object → eye: view_matrix · model_matrix"),
    "view_projection_matrix": ("mat4", "world → clip: projection_matrix · view_matrix"),
    "model_view_projection_matrix": ("mat4", "object → clip: projection · view · model"),
    "normal_matrix": ("mat3", "normals object → eye: the inverse transpose of mat3(view · model)"),
    "model_normal_matrix": ("mat3", "normals object → world: the inverse transpose of mat3(model)"),
    "camera.position": ("vec4", "the eye's position in world space (w = 1)"),
    "num_lights": ("int", "number of lights in use"),
    "frame.index": ("int", "the frame's number in an animated scene (0, 1, …; 0 in a still scene)"),
    "frame.count": ("int", "how many frames the animated scene has (1 in a still scene)"),
    "frame.time": ("float", "the frame's time in seconds: index × the scene's time_step (0 in a still scene)"),
}
LIGHT_FIELDS = {  # {who}: "the light", "light i", "light 2"
    "position": ("vec4", "position of {who} in **world** space: w = 0 directional (xyz points *to* the light), "
                         "w = 1 point"),
    "position_eye": ("vec4", "position of {who} in **eye** space (the view matrix already applied): w = 0 "
                             "directional (xyz points *to* the light), w = 1 point"),
    "Ia": ("vec4", "ambient colour of {who}"), "Id": ("vec4", "diffuse colour of {who}"),
    "Is": ("vec4", "specular colour of {who}"),
    "direction": ("vec3", "unit vector **towards** {who}, a directional light, in **world** space: its position's "
                          "xyz normalised (w = 0)"),
    "direction_eye": ("vec3", "unit vector **towards** {who}, a directional light, in **eye** space (the view "
                              "matrix already applied; w = 0)"),
    "travel": ("vec3", "unit vector along which the light of {who}, a directional light, travels, in **world** "
                       "space: −direction (w = 0)"),
    "travel_eye": ("vec3", "unit vector along which the light of {who}, a directional light, travels, in **eye** "
                           "space: −direction_eye (w = 0)"),
}
# Light values derived from a directional light's one ``position`` (w = 0): (in eye space, sign). Nothing
# else states them, so they cannot disagree with it, and whatever moves the light (an orbit, grader design,
# grader stress) turns them too; a point light has none (binding one for it is refused when the YAML is read).
LIGHT_DIRECTIONS = {"direction": (False, 1.0), "direction_eye": (True, 1.0), "travel": (False, -1.0),
                    "travel_eye": (True, -1.0)}
MATERIAL_FIELDS = {
    "Ka": ("vec4", "material's ambient reflectance"), "Kd": ("vec4", "material's diffuse reflectance"),
    "Ks": ("vec4", "material's specular reflectance"), "shininess": ("float", "specular exponent"),
}
# Colours may be written with 3 numbers in the YAML; they are stored RGBA with alpha 1.
COLOUR_FIELDS = ("Ia", "Id", "Is", "Ka", "Kd", "Ks")

_NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\[(i|\d+)\])?(\.[A-Za-z_][A-Za-z0-9_]*(\[\d+\])?)*$")
_TYPE_RE = re.compile(r"^(\w+)\s*(?:\[\s*(\d+)\s*\])?$")
_VALUE_RE = re.compile(
    r"^(?:(?P<scene>model_matrix|view_matrix|projection_matrix|model_view_matrix|view_projection_matrix"
    r"|model_view_projection_matrix|normal_matrix|model_normal_matrix|camera\.position|num_lights"
    r"|frame\.index|frame\.count|frame\.time)"
    r"|light\.(?P<light>\w+)|lights\[(?P<index>i|\d+)\]\.(?P<lights>\w+)|material\.(?P<material>\w+)"
    r"|uniforms\.(?P<uniform>\w+)|textures\.(?P<texture>\w+))$")
_VERSION_RE = re.compile(r"^(\d{3})(?:\s+(core|compatibility|es))?$")
MAX_COUNT = 64  # array elements per uniform: far above any lighting exercise, far below a GL limit


class InterfaceError(ValueError):
    """A declaration that cannot be bound; ``where`` is the YAML path, the message says why."""


@dataclass(frozen=True)
class ValueRef:
    """One parsed ``value:`` expression."""

    kind: str  # scene | light | material | uniform | texture
    field: str  # the scene value's name, the light or material field, the uniform or texture name
    index: int | str | None = None  # for lights: None (light = lights[0]), an int, or "i" (the array element)
    text: str = ""

    @property
    def light_field(self) -> str:
        """The field a light must carry for this value (``position_eye`` and the directions read ``position``)."""
        if self.field in LIGHT_DIRECTIONS:
            return "position"
        return self.field[:-4] if self.field.endswith("_eye") else self.field


def parse_value(text: str) -> ValueRef:
    m = _VALUE_RE.match(text.strip())
    if not m:
        raise InterfaceError(
            f"unknown value {text!r}: one of {', '.join(SCENE_VALUES)}, light.FIELD, lights[i].FIELD, "
            f"material.FIELD, uniforms.NAME, textures.NAME")
    g = m.groupdict()
    if g["scene"]:
        return ValueRef("scene", g["scene"], text=text)
    if g["light"]:
        return ValueRef("light", g["light"], None, text)
    if g["lights"]:
        index = g["index"] if g["index"] == "i" else int(g["index"])
        return ValueRef("light", g["lights"], index, text)
    if g["material"]:
        return ValueRef("material", g["material"], text=text)
    if g["uniform"]:
        return ValueRef("uniform", g["uniform"], text=text)
    return ValueRef("texture", g["texture"], text=text)


@dataclass(frozen=True)
class UniformDecl:
    """One ``uniforms:`` entry as written (before ``[i]`` names are expanded)."""

    name: str  # as in GLSL; may hold "[i]"
    type: GLSLType
    value: ValueRef
    count: int = 0  # 0: not an array
    doc: str = ""
    line: int = 0

    @property
    def expands(self) -> bool:
        """``u_lights[i].position``: one uniform per element, not one array uniform."""
        return "[i]" in self.name

    def element_names(self) -> list[str]:
        if self.expands:
            return [self.name.replace("[i]", f"[{k}]") for k in range(self.count)]
        return [self.name]


@dataclass(frozen=True)
class Uniform:
    """One uniform as the program sees it (``[i]`` expanded): what is uploaded and checked."""

    name: str
    type: GLSLType
    length: int  # 1, or the array's element count
    decl: UniformDecl
    element: int | None = None  # which element of an expanded declaration


@dataclass(frozen=True)
class Interface:
    glsl: tuple  # accepted version lines, normalised: ("330 core",), ("300 es",), ("100",), ("120",)
    attributes: tuple  # ((glsl name, stream), ...)
    declarations: tuple  # UniformDecl, in the YAML's order
    unused_light: dict | None = None  # raw fields of the light array slots past num_lights hold

    @property
    def uniforms(self) -> tuple:
        """Every uniform the grader sets, expanded, in declaration order."""
        out = []
        for d in self.declarations:
            if d.expands:
                out += [Uniform(n, d.type, 1, d, k) for k, n in enumerate(d.element_names())]
            else:
                out.append(Uniform(d.name, d.type, max(1, d.count), d))
        return tuple(out)

    @property
    def uniform_map(self) -> dict:
        return {u.name: u for u in self.uniforms}

    @property
    def attribute_map(self) -> dict:
        return dict(self.attributes)

    @property
    def streams(self) -> tuple:
        return tuple(dict.fromkeys(s for _, s in self.attributes))

    def light_slots(self) -> int:
        """How many lights a scene may list: the smallest array over ``lights[i]``; else the highest
        fixed index read + 1 (``light.`` is ``lights[0]``)."""
        arrays = [d.count for d in self.declarations if d.value.kind == "light" and d.value.index == "i"]
        if arrays:
            return min(arrays)
        fixed = [d.value.index + 1 for d in self.declarations
                 if d.value.kind == "light" and isinstance(d.value.index, int)]
        return max(fixed, default=1)

    def reads(self, kind: str) -> set:
        """Fields read of one kind: light fields, material fields, uniform names, texture names."""
        if kind == "light":
            return {d.value.light_field for d in self.declarations if d.value.kind == "light"}
        return {d.value.field for d in self.declarations if d.value.kind == kind}

    def canonical(self) -> dict:
        """The interface as declared (what decides a render: the names, types and values bound; not the docs)."""
        return {"glsl": list(self.glsl), "attributes": [list(a) for a in self.attributes],
                "uniforms": [[d.name, d.type.name, d.value.text, d.count] for d in self.declarations],
                "unused_light": self.unused_light}


# GLSL 1.10 and 1.20 (desktop, before profiles) and GLSL ES 1.00 (WebGL 1): written without a profile
LEGACY_VERSIONS = ("100", "110", "120")
ES_NUMBERS = ("100", "300", "310", "320")


def normalise_version(text: str) -> str:
    """An accepted ``#version`` line, as an interface's ``glsl:`` lists it, or InterfaceError saying why.

    ``"330"`` → ``"330 core"`` (GLSL ≥ 1.50 defaults to core); ``"300 es"`` stays; ``"100"`` (or ``"100 es"``)
    → ``"100"``: GLSL ES 1.00, WebGL 1, whose version line is ``#version 100``; ``"110"`` and ``"120"`` stay
    as they are (desktop GLSL before profiles: compiled in a compatibility-profile context, see
    :func:`context_profile`).
    """
    m = _VERSION_RE.match(" ".join(str(text).split()))
    if not m:
        raise InterfaceError(f"{text!r} is not a GLSL version line such as \"330 core\", \"300 es\" or \"100\"")
    number, profile = m.group(1), m.group(2)
    if number == "100" and profile in (None, "es"):
        return "100"
    if profile == "es" or number in ES_NUMBERS and profile is None:
        if number not in ES_NUMBERS:
            raise InterfaceError(f"GLSL ES {number} is not supported: use \"100\" (WebGL 1), \"300 es\" "
                                 f"(WebGL 2) or newer")
        return f"{number} es"
    if number in ("110", "120"):
        if profile is not None:
            raise InterfaceError(f"GLSL {number} has no profiles (they came with GLSL 1.50): write \"{number}\"")
        return number
    if int(number) < 330:
        raise InterfaceError(f"GLSL {number} is not supported: use \"110\" or \"120\" (legacy desktop GLSL), "
                             f"\"100\" (WebGL 1), or \"330\" and newer")
    return f"{number} {profile or 'core'}"


def context_profile(version: str) -> str:
    """The OpenGL context a normalised version compiles in: ``"compatibility"`` for GLSL 1.10 and 1.20 (and
    a ``compatibility`` version line), which a core profile need not accept and whose built-in varyings
    follow compatibility rules (``gl_FrontColor`` is clamped to [0, 1]); ``"core"`` for every other,
    GLSL ES 1.00 and 3.x included (the core context exposes ARB_ES2_compatibility and ARB_ES3_compatibility)."""
    return "compatibility" if version in ("110", "120") or version.endswith(" compatibility") else "core"


def is_legacy(version: str) -> bool:
    """GLSL 1.x (ES 1.00, 1.10, 1.20): ``attribute``/``varying`` and ``gl_FragColor``, no ``in``/``out``."""
    return version in LEGACY_VERSIONS


def parse_type(text: str) -> tuple[GLSLType, int]:
    """``"vec4"`` → (vec4, 0); ``"vec4[8]"`` → (vec4, 8)."""
    m = _TYPE_RE.match(str(text).strip())
    if not m or m.group(1) not in TYPES:
        raise InterfaceError(f"unknown type {text!r} (one of {', '.join(TYPES)}, optionally with [N])")
    return TYPES[m.group(1)], int(m.group(2)) if m.group(2) else 0


def check_name(name: str) -> None:
    if not isinstance(name, str) or not _NAME_RE.match(name) or name.startswith("gl_"):
        raise InterfaceError(f"{name!r} is not a GLSL uniform name (e.g. u_kd, u_light.position, "
                             f"u_lights[i].position; gl_ names are reserved)")


# --------------------------------------------------------------------------- values

def _inverse_transpose3(m: np.ndarray) -> np.ndarray:
    return np.linalg.inv(np.asarray(m, np.float64)[:3, :3]).T


def scene_value(name: str, model: np.ndarray, view: np.ndarray, projection: np.ndarray, eye, lights: int):
    """One of :data:`SCENE_VALUES`, float64 (``num_lights`` an int)."""
    if name == "model_matrix":
        return model
    if name == "view_matrix":
        return view
    if name == "projection_matrix":
        return projection
    if name == "model_view_matrix":
        return view @ model
    if name == "view_projection_matrix":
        return projection @ view
    if name == "model_view_projection_matrix":
        return projection @ view @ model
    if name == "normal_matrix":
        return _inverse_transpose3(view @ model)
    if name == "model_normal_matrix":
        return _inverse_transpose3(model)
    if name == "camera.position":
        return np.array([*eye, 1.0])
    if name == "num_lights":
        return np.array(lights)
    raise KeyError(name)


def coerce(value, t: GLSLType, what: str) -> np.ndarray:
    """A value as a uniform of type ``t`` takes it (float64 or int64), or InterfaceError saying why.

    A vec4 into a vec3 takes xyz (a position with its w, a colour with its alpha); a mat4
    into a mat3 takes the upper-left 3×3, as GLSL's mat3(m) does; a mat3 into a mat4 is
    embedded in the identity. Integers are exact; a bool is 0 or 1.
    """
    a = np.asarray(value)
    if t.base == "sampler":
        raise InterfaceError(f"{what}: a sampler takes a texture (textures.NAME)")
    if a.dtype == bool:
        a = a.astype(np.int64)
    if not np.issubdtype(a.dtype, np.number):
        raise InterfaceError(f"{what}: expected numbers for a {t.name}, got {value!r}")
    shape = t.shape
    if len(shape) == 2:
        n = shape[0]
        if a.shape == (n, n):
            pass
        elif a.shape == (4, 4) and n < 4:
            a = a[:n, :n]
        elif a.shape == (3, 3) and n == 4:
            m = np.eye(4)
            m[:3, :3] = a
            a = m
        elif a.size == n * n:
            a = a.reshape(n, n)  # written row by row in the YAML, as it reads
        else:
            raise InterfaceError(f"{what}: a {t.name} needs {n}x{n} numbers, got shape {a.shape}")
        return np.asarray(a, np.float64)
    if len(shape) == 1:
        n = shape[0]
        a = a.reshape(-1)
        if a.size == 4 and n == 3:
            a = a[:3]
        if a.size != n:
            raise InterfaceError(f"{what}: a {t.name} needs {n} numbers, got {a.size}")
    elif a.size != 1:
        raise InterfaceError(f"{what}: a {t.name} is one number, got {a.size}")
    else:
        a = a.reshape(())
    if t.base in ("int", "uint", "bool"):
        if not np.all(np.isfinite(a.astype(np.float64))) or np.any(a != np.round(a)):
            raise InterfaceError(f"{what}: a {t.name} takes whole numbers, got {value!r}")
        a = a.astype(np.int64)
        if t.base == "uint" and np.any(a < 0):
            raise InterfaceError(f"{what}: a {t.name} takes numbers >= 0, got {value!r}")
        if t.base == "bool":
            a = (a != 0).astype(np.int64)
        return a
    a = np.asarray(a, np.float64)
    if not np.all(np.isfinite(a)):
        raise InterfaceError(f"{what}: not a finite number: {value!r}")
    return a


def describe_value(ref: ValueRef) -> str:
    """What a value holds, in the handout's words."""
    if ref.kind == "scene":
        return SCENE_VALUES[ref.field][1]
    if ref.kind == "light":
        who = "the light" if ref.index is None else "light i" if ref.index == "i" else f"light {ref.index}"
        if ref.field in LIGHT_FIELDS:
            return LIGHT_FIELDS[ref.field][1].format(who=who)
        if ref.field.endswith("_eye"):
            return f"{ref.light_field} of {who} in eye space (the view matrix applied; set per scene)"
        return f"{ref.field} of {who} (set per scene)"
    if ref.kind == "material":
        return MATERIAL_FIELDS.get(ref.field, (None, f"material's {ref.field} (set per scene)"))[1]
    if ref.kind == "uniform":
        return f"set per scene (`{ref.field}` in the scene list below)"
    return f"the texture `{ref.field}`"


def light_direction(position, view: np.ndarray | None = None) -> np.ndarray:
    """The unit vector towards a directional light (``position`` w = 0), as (x, y, z, 0) float64: in world
    space, or in eye space where ``view`` is given (the view matrix applied to the direction, w = 0).

    The one place this is computed: the uniforms ``light.direction``/``direction_eye`` (and ``travel``,
    its negation) and the oracle's and coverage's l of a directional light read it. InterfaceError for a
    point light (w = 1), which has no single direction."""
    p = np.asarray(position, np.float64).reshape(-1)
    if p.size != 4 or p[3] != 0.0:
        raise InterfaceError("a light direction is defined for a directional light (position with w = 0) only; "
                             "this light is a point light (w = 1): bind light.position or light.position_eye for it")
    d = p if view is None else np.asarray(view, np.float64) @ p
    length = np.linalg.norm(d[:3])
    if not length:
        raise InterfaceError("a directional light needs a non-zero direction")
    return np.array([*(d[:3] / length), 0.0])


def light_field_value(fields: dict, name: str, view: np.ndarray):
    """A light's field by name; ``X_eye`` is the view matrix applied to X (w kept; a 3-vector is a direction);
    the :data:`LIGHT_DIRECTIONS` are derived from ``position`` (:func:`light_direction`)."""
    if name in LIGHT_DIRECTIONS and "position" in fields:
        eye, sign = LIGHT_DIRECTIONS[name]
        d = light_direction(fields["position"], view if eye else None)
        d[:3] *= sign
        return d
    if name in fields:
        return fields[name]
    if name.endswith("_eye") and name[:-4] in fields:
        v = np.asarray(fields[name[:-4]], np.float64).reshape(-1)
        if v.size == 4:
            return view @ v
        if v.size == 3:
            return view[:3, :3] @ v
        raise InterfaceError(f"{name}: only a 3- or 4-vector can be moved to eye space")
    raise KeyError(name)


def finite(x) -> bool:
    return all(math.isfinite(float(v)) for v in np.asarray(x, np.float64).reshape(-1))
