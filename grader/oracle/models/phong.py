"""``phong``: the lecture's model with Phong's specular term, summed over the scene's lights:
``Ka·Ia + max(Kd·(l·n)·Id, 0) + Ks·Is·max(r·v, 0)^s``, r = reflect(-l, n) = 2(n·l)n − l."""

from __future__ import annotations

import numpy as np

from ...course.model import Scene
from ..raster import Fragments
from .common import colours, dot, light_vectors, shininess, spec_pow


def shade(scene: Scene, f: Fragments, pow_error: int = 0):
    ka, kd, ks = colours(scene.material)
    s = shininess(scene.material)
    color = np.zeros(f.epos.shape)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for l, n, v, _, ia, id_, is_ in light_vectors(scene, f.epos, f.enorm):
            ln = dot(l, n)
            r = 2.0 * ln[:, None] * n - l
            lobe = spec_pow(np.maximum(dot(r, v), 0.0), s, pow_error)
            diffuse = np.maximum((kd * id_) * ln[:, None], 0.0)  # max() per channel, as the solution
            color += ka * ia + diffuse + (ks * is_) * lobe[:, None]
    return color, np.zeros(f.epos.shape[0], np.int64)
