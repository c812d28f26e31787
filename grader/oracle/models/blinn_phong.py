"""``blinn_phong``, the lecture's model, summed over the scene's lights:
``Ka·Ia + max(Kd·(l·n)·Id, 0) + Ks·Is·max(n·h, 0)^s``, h = normalize(l + v), in eye space, from the
scene's own lights and material (independent of the names the interface gives them)."""

from __future__ import annotations

import numpy as np

from ...course.model import Scene
from ..raster import Fragments
from .common import colours, dot, light_vectors, shininess, spec_pow


def lit(scene: Scene, epos: np.ndarray, enorm: np.ndarray, pow_error: int = 0):
    """(colour (n, 3), label (n,) zeros: the model is smooth) of fragments at ``epos`` with normal ``enorm``
    (any length): also the lighting the normal- and environment-mapping models build on."""
    ka, kd, ks = colours(scene.material)
    s = shininess(scene.material)
    color = np.zeros(epos.shape)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for l, n, v, h, ia, id_, is_ in light_vectors(scene, epos, enorm):
            lobe = spec_pow(np.maximum(dot(n, h), 0.0), s, pow_error)
            diffuse = np.maximum((kd * id_) * dot(l, n)[:, None], 0.0)  # max() per channel, as the solution
            color += ka * ia + diffuse + (ks * is_) * lobe[:, None]
    return color, np.zeros(epos.shape[0], np.int64)


def shade(scene: Scene, f: Fragments, pow_error: int = 0):
    return lit(scene, f.epos, f.enorm, pow_error)
