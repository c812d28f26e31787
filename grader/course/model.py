"""The course as objects: Assignment, Scene (a still scene, or an animation and its frames), Frame,
Light, Material, Camera, Thresholds and the rest, as the parser (grader/course/parse.py) builds them.

Nothing here reads a file or renders; :meth:`Scene.uniforms` is the exact set of values the GL renderer
uploads, in the interface's names, and :attr:`Scene.render_hash` the scene's identity as declared
(docs/architecture.md, "Identity").
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from .. import meshes
from ..interface import LIGHT_DIRECTIONS, Interface, InterfaceError, coerce, light_field_value, scene_value
from .transforms import look_at, perspective, rotation, translation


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
    # the color stream the mesh is given (meshes.with_vertex_colors): "by_normal", "by_position" or an
    # RGBA tuple; None: the OBJ file's own colours, if any (a built-in shape has none)
    vertex_colors: str | tuple | None = None

    def build(self) -> meshes.Mesh:
        mesh = self._shape()
        return mesh if self.vertex_colors is None else meshes.with_vertex_colors(mesh, self.vertex_colors)

    def _shape(self) -> meshes.Mesh:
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
        shape = self._describe_shape()
        vc = self.vertex_colors
        if vc is None:
            return shape
        if isinstance(vc, str):
            return f"{shape}, vertex colours {vc.replace('_', ' ')}"
        return f"{shape}, vertex colour ({', '.join(f'{x:g}' for x in vc)})"

    def _describe_shape(self) -> str:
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
        """What identifies the geometry: parameters, or the OBJ file's bytes; and the vertex colours declared,
        where they are (a mesh without ``vertex_colors:`` keeps the key it always had)."""
        base = "obj:" + self.file_digest if self.kind == "obj" else json.dumps([self.kind, list(self.params)])
        if self.vertex_colors is None:
            return base
        return f"{base}|vertex_colors:{json.dumps(self.vertex_colors)}"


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
class Frame:
    """Where a frame of an animation is: its index of ``count``, and its ``frame.time`` (seconds). A frame is
    drawn as a :class:`Scene` of its own whose ``frame``, ``frame_count`` and ``frame_time`` are these."""

    index: int
    count: int
    time: float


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

    @property
    def frame_info(self) -> Frame | None:
        """This render's place in its animation; None for a still scene (or an animation as a whole)."""
        return None if self.frame is None else Frame(self.frame, self.frame_count, self.frame_time)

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
            except InterfaceError as exc:
                if ref.field not in LIGHT_DIRECTIONS:
                    raise
                which = f"light {k}" if k < len(self.lights) else "the interface's unused_light"
                kind = "is a point light (position w = 1)" if np.ravel(fields["position"])[-1] else \
                    "has the zero direction"
                raise InterfaceError(f"{what} reads {ref.text}, the direction of a directional light, but {which} "
                                     f"{kind}: give it w = 0, or bind its position "
                                     f"({ref.text.split('.')[0]}.position or .position_eye)") from exc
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
    holds its fragment shader (and its vertex shader, else the model's is used), named as the assignment's
    ``files:`` say."""

    name: str
    description: str  # plain words for the handout: what this variant does differently


MODEL = "model"  # the name the result gives the model solution where an assignment has variants
# the names of an assignment's two shader files, (vertex, fragment), where its YAML has no ``files:``
DEFAULT_FILES = ("shader.vert", "shader.frag")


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
    # the light fields that are directions in world space (the lighting model's and the design: key's
    # light_directions): grader design turns them with their light (re-aiming a spotlight that would miss
    # the object); the handout calls a positional light that gives one a spotlight
    light_directions: tuple = ()
    strict: bool = False  # portability warnings (grader/portability.py) fail the assignment
    # accepted variants of the model solution: each its own solution and reference images; a scene
    # passes when the render matches the model's or any variant's (docs/assignments.md, "Accepted variants")
    variants: tuple = ()
    lighting_options: tuple = ()  # ((option, value), ...): the lighting model's options (Scene.lighting_options)
    # (vertex, fragment): the file names of a submission's, the solution's, the template's and every corpus
    # case's shaders (``files:``); what every message, handout, bundle and upload check names
    files: tuple = DEFAULT_FILES

    @property
    def vertex_file(self) -> str:
        return self.files[0]

    @property
    def fragment_file(self) -> str:
        return self.files[1]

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

