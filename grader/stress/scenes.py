"""Adversarial scenes derived from an assignment's own (pure: no GL, no I/O).

Each visible scene of the assignment yields variants made with ``dataclasses.replace``:
shininess 0, 0.5, 1, 10^3, 10^4 (and the lighting model's own material sweeps, e.g. Cook-Torrance's
roughness 0.02 and 1, metallic 0 and 1); a grazing, a back-lit and an exactly-opposite
directional light (l = -v at the image centre, so l + v = 0 and h = normalize(0)); a point
light on the surface (at the mesh vertex nearest the eye); the whole scene scaled by 10^-3
and 10^3 (model, camera and point lights together, where the assignment's lighting model
has no attenuation, so a correct shader renders the same image); and a mesh whose normals are
zero, tiny or huge (:func:`degenerate_normals`). Renders are capped at 128 x 128 pixels and
never multisampled: the probe's sentinel colour must not be averaged with its neighbours.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..meshes import Mesh
from ..lighting import model
from ..course.model import Camera, Scene, Transform

MAX_RESOLUTION = 128
SHININESS = (0.0, 0.5, 1.0, 1e3, 1e4)
SCALES = (1e-3, 1e3)
PERTURBATION = 1e-5  # relative change of a uniform for the continuity test


@dataclass(frozen=True)
class Variant:
    scene: Scene  # the scene as rendered (its name is "<base>/<variant>")
    base: Scene
    kind: str  # shininess | material (a lighting model's own field swept) | light | scale | normals | base
    probe: bool = True  # run the UB probe (not where the input itself is undefined, see docs/security.md)
    mesh: Mesh | None = None  # a replacement mesh (degenerate normals)
    mesh_key: str = ""


def _name(base: Scene, suffix: str) -> str:
    return f"{base.name}/{suffix}"


def stress_base(scene: Scene) -> Scene:
    """The scene at the stress resolution (aspect kept), without MSAA."""
    w, h = scene.resolution
    f = min(1.0, MAX_RESOLUTION / max(w, h))
    return dataclasses.replace(scene, resolution=(max(8, round(w * f)), max(8, round(h * f))), msaa=0)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def _with_light(scene: Scene, suffix: str, position) -> Scene:
    light = dataclasses.replace(scene.lights[0], position=tuple(float(x) for x in position))
    return dataclasses.replace(scene, name=_name(scene, suffix), lights=(light,))


def nearest_vertex_world(scene: Scene, mesh: Mesh) -> np.ndarray:
    """The mesh vertex (world space) nearest the eye: a visible point on the surface."""
    p = np.c_[mesh.positions.astype(np.float64), np.ones(len(mesh.positions))] @ scene.model_matrix.T
    d = np.linalg.norm(p[:, :3] - np.asarray(scene.camera.eye), axis=1)
    return p[int(np.argmin(d)), :3]


def scaled(scene: Scene, s: float, suffix: str) -> Scene:
    t = scene.transform
    c = scene.camera
    transform = Transform(tuple(s * x for x in t.translate), t.rotate, tuple(s * x for x in t.scale))
    camera = Camera(tuple(s * x for x in c.eye), tuple(s * x for x in c.target), c.up, c.fov_y, s * c.near, s * c.far)
    lights = tuple(dataclasses.replace(li, position=li.position if li.is_directional else
                                       (*(s * x for x in li.position[:3]), 1.0)) for li in scene.lights)
    return dataclasses.replace(scene, name=_name(scene, suffix), transform=transform, camera=camera, lights=lights)


def degenerate_normals(mesh: Mesh) -> Mesh:
    """The same triangles with normals zero on the top fifth, tiny on the next, huge elsewhere.

    A zero normal is exactly what an exporter writes for a degenerate face; interpolation
    between zero, 1e-6-long and 1e3-long normals gives every length in between.
    """
    y = mesh.positions[:, 1].astype(np.float64)
    lo, hi = float(y.min()), float(y.max())
    t = (y - lo) / (hi - lo) if hi > lo else np.zeros_like(y)
    factor = np.where(t > 0.8, 0.0, np.where(t > 0.6, 1e-6, 1e3))
    normals = np.ascontiguousarray(mesh.normals * factor[:, None], dtype=np.float32)
    return dataclasses.replace(mesh, normals=normals, name=mesh.name + " (degenerate normals)")


def variants(base_scene: Scene, mesh: Mesh) -> list[Variant]:
    """Every adversarial variant of one scene (``mesh`` is the scene's built mesh)."""
    base = stress_base(base_scene)
    out = [Variant(base, base, "base")]
    for s in SHININESS if base.material.shininess is not None else ():
        scene = dataclasses.replace(base, name=_name(base, f"shininess_{s:g}"),
                                    material=dataclasses.replace(base.material, shininess=s))
        # pow(0, 0) is undefined by the spec, so at shininess 0 every shader that clamps the
        # base hits it on the dark side; the sweep there checks what the driver returns instead
        out.append(Variant(scene, base, "shininess", probe=s > 0))
    known = model(base.lighting_model)
    for field, values in known.material_sweeps if known is not None else ():
        fields = dict(base.material.extra)
        if field not in fields:
            continue
        for x in values:
            extra = tuple(sorted({**fields, field: float(x)}.items()))
            scene = dataclasses.replace(base, name=_name(base, f"{field}_{x:g}"),
                                        material=dataclasses.replace(base.material, extra=extra))
            out.append(Variant(scene, base, "material"))
    if not base.lights:  # nothing lights the scene: only the base render is stressed
        return out
    cam = base.camera
    forward = _unit(np.subtract(cam.target, cam.eye))
    right = _unit(np.cross(forward, cam.up))
    up = np.cross(right, forward)
    out.append(Variant(_with_light(base, "grazing_light", (*right, 0.0)), base, "light"))
    out.append(Variant(_with_light(base, "back_light", (*_unit(forward + 0.35 * up), 0.0)), base, "light"))
    out.append(Variant(_with_light(base, "light_opposite_viewer", (*forward, 0.0)), base, "light"))
    out.append(Variant(_with_light(base, "point_light_on_surface", (*nearest_vertex_world(base, mesh), 1.0)),
                       base, "light"))
    known = model(base.lighting_model)
    if known is not None and known.scale_invariant:  # a model with attenuation renders another picture
        for s in SCALES:
            out.append(Variant(scaled(base, s, f"scale_{s:g}"), base, "scale"))
    out.append(Variant(dataclasses.replace(base, name=_name(base, "degenerate_normals")), base, "normals",
                       probe=False, mesh=degenerate_normals(mesh), mesh_key=f"degenerate:{base.mesh.key()}"))
    return out


def perturbed(scene: Scene) -> list[tuple[str, Scene]]:
    """Copies of ``scene`` with one uniform changed by a relative 1e-5: (what changed, scene)."""
    m = scene.material
    out = []
    if m.shininess is not None:
        out.append(("shininess", dataclasses.replace(scene, material=dataclasses.replace(
            m, shininess=m.shininess * (1 + PERTURBATION) if m.shininess else PERTURBATION))))
    if not scene.lights:
        return out
    li = scene.lights[0]
    pos = np.asarray(li.position[:3], dtype=np.float64)
    offset = pos if li.is_directional else pos - np.asarray(scene.camera.target)
    size = np.linalg.norm(offset)
    # move it sideways: a direction change of 1e-5 radians, or 1e-5 of its distance
    side = np.cross(offset, (0.3, 1.0, 0.2))
    if not np.linalg.norm(side):
        side = np.array([1.0, 0.0, 0.0])
    moved = pos + _unit(side) * size * PERTURBATION
    light = dataclasses.replace(li, position=(*map(float, moved), li.position[3]))
    out.append(("light_position", dataclasses.replace(scene, lights=(light,) + tuple(scene.lights[1:]))))
    return out


def brightest_possible(scene: Scene) -> np.ndarray | None:
    """Per channel, the most a correct shader can give in ``scene`` (grader.lighting), None where the
    assignment names no lighting model: anything brighter came from unbounded maths."""
    known = model(scene.lighting_model)
    return known.brightest(scene) if known is not None else None
