"""``bump_mapping``: the lecture's Blinn-Phong (:mod:`.blinn_phong`) at a normal read from the scene's one
2D texture, a tangent-space normal map, carried to eye space by the fragment's TBN basis."""

from __future__ import annotations

import numpy as np

from ... import sampling
from ...course.model import Scene
from ..raster import Fragments
from .blinn_phong import lit
from .common import dot, normalize, only_texture


def perturbed_normal(scene: Scene, f: Fragments):
    """The normal-mapped eye-space normal (n, 3) and its undecided fragments (n,): the map's texel remapped
    to [-1, 1] and carried from tangent space by the fragment's TBN basis (N normalised, T made
    perpendicular to N and normalised, B = w·N×T)."""
    if f.uv is None or f.etangent is None:
        raise ValueError(f"{scene.assignment}/{scene.name}: normal mapping needs a mesh with texture coordinates")
    with np.errstate(invalid="ignore", divide="ignore"):
        N = normalize(f.enorm)
        t = f.etangent[:, :3]
        T = normalize(t - N * dot(N, t)[:, None])
        B = f.etangent[:, 3:4] * np.cross(N, T)
        texture = only_texture(scene, "2d")
        m = sampling.sample_2d(texture, f.uv)[:, :3] * 2.0 - 1.0  # level 0: every scene magnifies its normal map
        undecided = sampling.undecided(texture, f.uv)
        return normalize(T * m[:, 0:1] + B * m[:, 1:2] + N * m[:, 2:3]), undecided


def shade(scene: Scene, f: Fragments, pow_error: int = 0):
    n, undecided = perturbed_normal(scene, f)
    rgb, _ = lit(scene, f.epos, n, pow_error)
    return rgb, undecided.astype(np.int64)  # undecided texels as a label: the edge map keeps them out of the interior
