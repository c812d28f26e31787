"""Assignment YAML → validated :class:`~grader.course.model.Assignment` objects.

An assignment file (``assignments/<name>.yaml``) declares its GLSL interface (the course's
own names: :mod:`grader.interface`), optionally names a lighting model (:mod:`grader.lighting`)
and lists its scenes; ``defaults`` is merged into every scene (yamlcheck.merge_scene: a mesh of another
kind, a texture of another source, ``light:`` against ``lights:`` replace the default's whole). The file
is read and checked with grader/course/yamlcheck.py, so a mistake is reported as
``file:line: scenes[2].light.position: ...``;
the meshes and textures it names are read by grader/course/assets.py, its ``design:`` key checked by
grader/course/design.py (docs/assignments.md is the instructor's reference).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..interface import (LIGHT_DIRECTIONS, MAX_COUNT, STREAMS, Interface, InterfaceError, UniformDecl, check_name,
                         normalise_version, parse_type, parse_value)
from ..lighting import MODELS, LightingModel
from ..meshes import MeshError
from .assets import mesh_colors, read_mesh, read_textures
from .design import read_design
from .model import (DEFAULT_FILES, DEFAULT_RESOLUTION, DEFAULT_THRESHOLDS, MODEL, Assignment, Camera, Frame, Light,
                    Material, PartialCredit, Scene, Thresholds, Transform, Variant)
from .yamlcheck import (Checker, Map, SceneError, boolean, color, integer, load_yaml, mapping, merge_scene, num,
                        number, text, vec)

_TOP_KEYS = {"assignment", "title", "lighting_model", "summary", "order", "interface", "textures", "defaults",
             "scenes", "strict", "design", "variants", "files"}  # strict: grader/portability.py; design: grader/course/design.py
_SCENE_KEYS = {"name", "tests", "mesh", "model", "camera", "light", "lights", "material", "uniforms", "textures",
               "resolution", "points", "thresholds", "partial_credit", "hidden", "msaa", "background", "frames"}
# what a frame's override may change (the rest is the scene's: its name, points, pass rule, size)
_FRAME_KEYS = {"mesh", "model", "camera", "light", "lights", "material", "uniforms", "textures", "background"}
MAX_FRAMES = 64
_EXAMPLE_INTERFACE = ("e.g. interface: {glsl: [\"330 core\"], attributes: {position: position, normal: normal}, "
                      "uniforms: {model_matrix: {type: mat4, value: model_matrix}, ...}} (docs/assignments.md)")


def _field_value(c, v, where, line):
    """A light's or material's own field: a number or a list of numbers."""
    if isinstance(v, list):
        if not 1 <= len(v) <= 16:
            c.fail(where, line, f"expected 1 to 16 numbers, got {len(v)}")
        return tuple(float(number(c, x, f"{where}[{i}]", line)) for i, x in enumerate(v))
    return float(number(c, v, where, line))


def _uniform_value(c, v, where, line):
    """A scene's ``uniforms:`` value: a number, true/false, or a (nested) list of numbers."""
    if isinstance(v, bool):
        return v
    if isinstance(v, list):
        flat = [x for row in v for x in (row if isinstance(row, list) else [row])]
        if not 1 <= len(flat) <= 16 or any(isinstance(row, list) and len(row) != len(v[0]) for row in v):
            c.fail(where, line, f"expected a number or a list of up to 16 numbers, got {v!r}")
        nums = [number(c, x, where, line) for x in flat]
        rows = [len(row) for row in v if isinstance(row, list)]
        return tuple(float(x) for x in nums) if not rows else tuple(
            tuple(float(x) for x in row) for row in v)
    return number(c, v, where, line)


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
        directions = [d for d in declarations if d.value.kind == "light" and d.value.field in LIGHT_DIRECTIONS]
        if directions and not light.is_directional:
            c.fail(f"{uw}.position", c.line_of(v["unused_light"], "position") or c.line_of(v, "unused_light"),
                   f"uniform {directions[0].name} reads {directions[0].value.text}, the direction of a directional "
                   f"light, but the unused light is a point light (w = 1): give it w = 0")
    return Interface(tuple(glsl), tuple(attributes), tuple(declarations), unused)


def _reader_of(interface: Interface, kind: str, field: str) -> str:
    for d in interface.declarations:
        if d.value.kind == kind and (d.value.light_field if kind == "light" else d.value.field) == field:
            return f"uniform {d.name} reads {d.value.text}"
    return "the lighting model needs it"


def _read_light(c, v, where, line, allowed, required, interface=None):
    """``allowed`` None: any field (the interface's unused_light); ``required``: fields every light gives."""
    mapping(c, v, where, line)
    for key in v:
        if key in LIGHT_DIRECTIONS:  # else "unknown key", or (unused_light) a field silently never read
            c.fail(f"{where}.{key}", c.line_of(v, key),
                   f"'{key}' is not a light field: the grader derives light.{key} from the light's position "
                   f"(w = 0); a spotlight's own axis needs another name, e.g. spot_direction")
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
    base_raw = Map({k: v for k, v in raw.items() if k != "frames"})
    base_raw.line, base_raw.key_lines = raw.line, raw.key_lines
    frames = []
    for k in range(count):
        frame_raw = base_raw
        if overrides is not None:
            over = overrides[k]
            mapping(c, over, f"{fw}.overrides[{k}]", getattr(over, "line", 0) or c.line_of(spec, "overrides"))
            c.no_unknown(over, _FRAME_KEYS, f"{fw}.overrides[{k}]")
            frame_raw = merge_scene(copy.deepcopy(base_raw), over)
        scene = _read_scene(c, frame_raw, where, needs, base, assignment, textures,
                            frame=Frame(k, count, k * step))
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
                frame: Frame | None = None) -> Scene:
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

    tr = c.get(raw, "model", where, mapping, Map())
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
        textures = read_textures(c, raw["textures"], f"{where}.textures", c.line_of(raw, "textures"), base, textures)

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
    place: dict[str, Any] = {"frame": frame.index, "frame_count": frame.count, "frame_time": frame.time} \
        if frame else {}
    scene = Scene(
        assignment=assignment, lighting_model=needs.model.name if needs.model else None,
        lighting_options=needs.lighting_options, name=name,
        tests=c.get(raw, "tests", where, text, ""),
        mesh=c.get(raw, "mesh", where, lambda c_, v, w_, ln: read_mesh(c_, v, w_, ln, base)),
        transform=transform, camera=camera, lights=lights, material=material,
        resolution=(int(res[0]), int(res[1])), points=c.get(raw, "points", where, num(0, 1000), 1.0),
        thresholds=thresholds, partial=partial, hidden=c.get(raw, "hidden", where, boolean, False), msaa=msaa,
        background=c.get(raw, "background", where, vec((3,), 0, 1), (0.0, 0.0, 0.0)), interface=interface,
        values=values, textures=textures, line=raw.line,
        **place,
    )
    if "color" in interface.streams:
        _check_colors(c, raw, where, scene)
    _check_values(c, raw, where, scene)
    return scene


def _check_colors(c: Checker, raw, where, scene: Scene) -> None:
    """A mesh bound to the color stream has vertex colours: its ``vertex_colors:`` or its OBJ file's; else the
    scene's mesh line says so (never a student's compile error, nor an attribute left at its default)."""
    mesh = scene.mesh
    line = c.line_of(raw, "mesh")
    try:
        if mesh_colors(mesh):
            return
    except MeshError as exc:
        c.fail(f"{where}.mesh.file", c.line_of(raw["mesh"], "file") if isinstance(raw.get("mesh"), Map) else line,
               str(exc))
    name = next(n for n, s in scene.interface.attributes if s == "color")
    c.fail(f"{where}.mesh", line, f"attribute {name} takes the color stream, but the {mesh.describe()} has no vertex "
                                  f"colours: give the mesh 'vertex_colors: by_normal', 'by_position' or [r, g, b, a], "
                                  f"or an OBJ file whose every vertex is 'v x y z r g b'")


def _check_values(c: Checker, raw, where, scene: Scene) -> None:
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
        if d.value.kind == "uniform" and isinstance(raw.get("uniforms"), Map):
            line = c.line_of(raw["uniforms"], d.value.field)
        for k in (range(d.count) if d.count and not d.expands else [u.element]):
            try:
                scene.uniform_value(d, k)
            except InterfaceError as exc:
                path, at = f"{where}.{key}" if key else where, line
                if d.value.kind == "light" and d.value.field in LIGHT_DIRECTIONS:
                    path, at = _light_place(c, raw, d.value.index, k, path, at)
                c.fail(path, at, str(exc))


def _light_place(c: Checker, raw, index, element, path: str, line: int) -> tuple[str, int]:
    """(YAML path, line) of the position of the light a value reads (``light:``, or ``lights[k]``)."""
    k = 0 if index is None else element if index == "i" else index
    if "lights" in raw and isinstance(raw["lights"], list) and isinstance(k, int) and k < len(raw["lights"]):
        light, path = raw["lights"][k], f"{path}[{k}]"
    elif "light" in raw and k == 0:
        light = raw["light"]
    else:
        return path, line
    if isinstance(light, Map):
        return f"{path}.position", c.line_of(light, "position") or light.line or line
    return path, line


_ORDER_RE = re.compile(r"^order:\s*(-?\d+)\s*(#.*)?$", re.M)


def order_of(path: Path) -> int:
    """The optional top-level ``order:`` of an assignment file, read without parsing it (for listings)."""
    try:
        m = _ORDER_RE.search(path.read_text(encoding="utf-8", errors="replace"))
    except OSError:
        return 0
    return int(m.group(1)) if m else 0


def parse_assignment(path: Path, content: str | None = None) -> Assignment:
    """Read and validate one assignment YAML file; ``content``: that file's text as given (grader design's
    candidate scenes), its relative paths still read from the file's folder."""
    path = Path(path)
    c = Checker(path)
    doc = load_yaml(path, content)
    if not isinstance(doc, Map):  # the loader builds every mapping as a Map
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
    textures = read_textures(c, doc["textures"], "textures", c.line_of(doc, "textures"), path.parent) \
        if "textures" in doc else ()
    defaults = c.get(doc, "defaults", "", mapping, Map())
    design = read_design(c, doc["design"], c.line_of(doc, "design"), path.parent) if "design" in doc else {}
    # checked here (grader design's ranges), so a typo fails every verb
    directions = tuple(dict.fromkeys(tuple(needs.model.light_directions if needs.model else ())
                                     + design.get("light_directions", ())))
    for field in design.get("light_directions", ()):
        if field not in needs.light_fields:
            c.fail("design.light_directions", c.line_of(doc["design"], "light_directions"),
                   f"{field!r} is not a field the scenes' lights give (they give "
                   f"{', '.join(needs.light_fields) or 'no field but position'})")
    variants = _read_variants(c, doc["variants"], c.line_of(doc, "variants")) if "variants" in doc else ()
    files = _read_files(c, doc["files"], c.line_of(doc, "files")) if "files" in doc else DEFAULT_FILES
    raw_scenes = doc.get("scenes")
    if not isinstance(raw_scenes, list) or not raw_scenes:
        c.fail("scenes", c.line_of(doc, "scenes") or 1, "expected a non-empty list of scenes")
    scenes, seen = [], set()
    for i, raw in enumerate(raw_scenes):
        if not isinstance(raw, Map):
            c.fail(f"scenes[{i}]", c.line_of(doc, "scenes"), "each scene is a mapping")
        merged = merge_scene(copy.deepcopy(defaults), raw)
        scene = _read_scene(c, merged, f"scenes[{i}]", needs, path.parent, name, textures)
        for li in (li for s in (scene.frames or (scene,)) for li in s.lights):
            for field in directions:
                value = li.fields().get(field)
                if value is not None and (not isinstance(value, tuple) or len(value) not in (3, 4)):
                    c.fail(f"scenes[{scene.name}]", raw.line, f"light field {field!r} is a direction "
                                                              f"(light_directions): give it 3 numbers, x y z "
                                                              f"(or 4, w kept)")
        if scene.name in seen:
            c.fail(f"scenes[{i}].name", raw.line, f"duplicate scene name {scene.name!r}")
        seen.add(scene.name)
        scenes.append(scene)
    return Assignment(name, c.get(doc, "title", "", text), model_name, c.get(doc, "summary", "", text, ""),
                      tuple(scenes), path, interface, strict=c.get(doc, "strict", "", boolean, False),
                      variants=variants, lighting_options=options, files=files,
                      light_directions=directions)


_FILE_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}$")
_NOT_SHADERS = {"case.yaml", "template.yaml", "variants"}  # what a solution or corpus folder holds besides


def _read_files(c, raw, line) -> tuple:
    """``files: {vertex: NAME, fragment: NAME}`` → (vertex, fragment), each defaulting to DEFAULT_FILES'."""
    mapping(c, raw, "files", line)
    c.no_unknown(raw, {"vertex", "fragment"}, "files")
    out = []
    for stage, default in zip(("vertex", "fragment"), DEFAULT_FILES):
        name = c.get(raw, stage, "files", text, default)
        at = c.line_of(raw, stage)
        if not _FILE_NAME.match(name) or name in _NOT_SHADERS or name.endswith("."):
            c.fail(f"files.{stage}", at, f"{name!r} is not a file name a submission can hold: letters, digits, "
                                         f"_ . and -, no folder, not hidden (e.g. phong.{stage[:4]})")
        out.append(name)
    if out[0] == out[1]:
        c.fail("files", line, f"the vertex and the fragment shader need two names, not {out[0]!r} twice")
    return tuple(out)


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
