"""The oracle's render of a scene: the pipeline (:mod:`.raster`), the scene's lighting model
(:mod:`.models`) per fragment, and the edge map that tells the comparison which pixels a sub-pixel
change of the raster may move."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..course.model import Scene
from .models import SHADERS
from .raster import pipeline


@dataclass
class OracleFrame:
    """The oracle's render of one scene (rows top to bottom, like :class:`grader.gl.Frame`)."""

    color: np.ndarray  # (h, w, 3) float64, unclamped
    coverage: np.ndarray  # (h, w) bool
    depth: np.ndarray  # (h, w) float64 window depth in [0, 1]; 1 where uncovered
    triangle: np.ndarray  # (h, w) int: index of the mesh triangle seen there, -1 where uncovered
    edges: np.ndarray  # (h, w) bool: next to a jump a sub-pixel shift can move (see discontinuities)


def render(scene: Scene, mesh=None, projection_matrix=None, pow_error: int = 0, sampling: str = "gpu") -> OracleFrame:
    """Render one scene in float64: colour (h, w, 3) and coverage (h, w), rows top to bottom.

    ``projection_matrix`` overrides the camera's (e.g. a jittered one); ``mesh`` defaults
    to the scene's mesh; ``pow_error`` ±1 evaluates pow() at the edge of the precision
    GLSL allows (:func:`.models.common.spec_pow`); ``sampling`` "gpu" samples textures with the implementation
    choices GPUs make (per-quad derivatives, 8-bit weights: grader/sampling.py), "spec" by the
    specification's formulas read literally (per-pixel derivatives, real weights).
    """
    if sampling not in ("gpu", "spec"):
        raise ValueError(f"sampling is 'gpu' or 'spec', not {sampling!r}")
    if scene.lighting_model not in SHADERS:
        raise ValueError(f"the oracle has no formula for lighting model {scene.lighting_model!r}")
    if mesh is None:
        from ..draw import mesh_for

        mesh = mesh_for(scene)
    r = pipeline(scene, mesh, projection_matrix, sampling)
    covered, depth = r.covered, r.depth
    width, height = scene.resolution
    rgb, lab = SHADERS[scene.lighting_model](scene, r.fragments, pow_error)

    color = np.empty((height, width, 3))
    color[:] = np.asarray(scene.background, np.float64)
    color[covered] = rgb
    label = np.full((height, width), -1, np.int64)
    label[covered] = lab
    triangle = np.full((height, width), -1, np.int64)
    triangle[covered] = r.triangle
    # GL window rows run bottom to top; images here run top to bottom
    color, covered, depth, triangle, label = (x[::-1].copy() for x in (color, covered, depth, triangle, label))
    edges = discontinuities(triangle, label, _weld(mesh, texcoords=bool(scene.textures)))
    return OracleFrame(color, covered, depth, triangle, edges)


def _weld(mesh, texcoords: bool = False) -> np.ndarray:
    """(t, 3) vertex ids where vertices with the same position and normal (and, for a textured scene,
    texture coordinates: a UV seam is a jump in the texture) are one."""
    key = np.c_[np.round(np.asarray(mesh.positions, np.float64), 5), np.round(np.asarray(mesh.normals, np.float64), 4)]
    if texcoords and mesh.texcoords is not None:
        key = np.c_[key, np.round(np.asarray(mesh.texcoords, np.float64), 5)]
    _, inverse = np.unique(key, axis=0, return_inverse=True)
    return inverse.reshape(-1)[mesh.indices.astype(np.int64)]


def discontinuities(triangle: np.ndarray, label: np.ndarray, welded: np.ndarray) -> np.ndarray:
    """Covered pixels next to a jump that a sub-pixel change of the raster can move.

    A pixel is marked when one of its 8 neighbours is uncovered, shows a triangle that
    shares no (welded) vertex with its own (an occlusion contour or a crease), or has a
    different ``label`` (a cel band or highlight boundary). Both sides are marked.
    """
    h, w = triangle.shape
    covered = triangle >= 0
    verts = np.where(covered[..., None], welded[np.maximum(triangle, 0)], -1)
    marked = np.zeros((h, w), bool)
    pad_t = np.pad(triangle, 1, constant_values=-1)
    pad_v = np.pad(verts, ((1, 1), (1, 1), (0, 0)), constant_values=-2)
    pad_l = np.pad(label, 1, constant_values=-1)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dy == 0 and dx == 0:
                continue
            nt = pad_t[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
            nv = pad_v[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
            nl = pad_l[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
            shares = (verts[..., :, None] == nv[..., None, :]).any(axis=(2, 3))
            jump = (nt < 0) | ((nt != triangle) & ~shares) | (nl != label)
            marked |= jump
    return marked & covered
