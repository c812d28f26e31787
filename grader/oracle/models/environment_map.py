"""``environment_map``: the lecture's Blinn-Phong (:mod:`.blinn_phong`) mixed with the scene's one cube map
read along the reflected view direction: ``(1 − ρ)·I + ρ·texture(env, reflect(−v, n))``, ρ the
material's ``reflectivity``."""

from __future__ import annotations

import numpy as np

from ...sampling import sample_cube
from ...course.model import Scene
from ..raster import Fragments
from .blinn_phong import lit
from .common import dot, normalize, only_texture


def reflection_world(scene: Scene, epos: np.ndarray, n: np.ndarray) -> np.ndarray:
    """r = reflect(-v, n) = 2(n·v)n − v, computed in eye space and turned to world space by the view's rotation
    (a look-at view is a rotation and a translation: world = Rᵀ·eye for directions)."""
    v = normalize(-epos)
    r = 2.0 * dot(n, v)[:, None] * n - v
    return r @ np.asarray(scene.view_matrix, np.float64)[:3, :3]  # rows: (Rᵀ r)ᵀ = rᵀ R


def shade(scene: Scene, f: Fragments, pow_error: int = 0):
    with np.errstate(invalid="ignore", divide="ignore"):
        n = normalize(f.enorm)
        phong, _ = lit(scene, f.epos, n, pow_error)
        env = sample_cube(only_texture(scene, "cube"), reflection_world(scene, f.epos, n))
    rho = float(np.ravel(dict(scene.material.extra)["reflectivity"])[0])
    return (1.0 - rho) * phong + rho * env[:, :3], np.zeros(len(phong), np.int64)
