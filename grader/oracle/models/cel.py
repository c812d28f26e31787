"""``cel``: the lecture's toon shading, summed over the scene's lights:
``Ka·Ia + Kd·Id·floor(max(l·n, 0)·L)/L + Ks·Is·step(0.5, max(n·h, 0)^s)``, L the scene's ``cel_levels``.

Its bands and highlight are piecewise constant: the label numbers them (band·2 + highlight, of the last
light) so that the oracle's edge map finds the jumps between them."""

from __future__ import annotations

import numpy as np

from ...course.model import Scene
from ..raster import Fragments
from .common import colours, dot, light_vectors, shininess, spec_pow


def shade(scene: Scene, f: Fragments, pow_error: int = 0):
    ka, kd, ks = colours(scene.material)
    s = shininess(scene.material)
    color = np.zeros(f.epos.shape)
    label = np.zeros(f.epos.shape[0], np.int64)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for l, n, v, h, ia, id_, is_ in light_vectors(scene, f.epos, f.enorm):
            lobe = spec_pow(np.maximum(dot(n, h), 0.0), s, pow_error)
            levels = int(dict(scene.values)["cel_levels"])
            band = np.floor(np.maximum(dot(l, n), 0.0) * levels)
            highlight = (lobe >= 0.5).astype(np.float64)  # step(0.5, x) = x < 0.5 ? 0 : 1
            color += ka * ia + (kd * id_) * (band / levels)[:, None] + (ks * is_) * highlight[:, None]
            label = np.nan_to_num(band, nan=-1).astype(np.int64) * 2 + highlight.astype(np.int64)
    return color, label
