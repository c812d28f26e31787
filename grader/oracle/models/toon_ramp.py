"""``toon_ramp``: cel shading whose bands come from the scene's ``ramp`` texture, summed over the scene's
lights: ``Ka·Ia + Kd·Id·ramp(max(l·n, 0), 0.5) + Ks·Is·step(0.5, max(n·h, 0)^s)``.

The label numbers the ramp texel read and the highlight step, per light: their boundaries are edges."""

from __future__ import annotations

import numpy as np

from ...sampling import texel_label
from ...course.model import Scene
from ..raster import Fragments
from .common import colours, dot, light_vectors, scene_texture, shininess, spec_pow


def shade(scene: Scene, f: Fragments, pow_error: int = 0):
    m = scene.material
    ka, kd, ks = colours(m)
    ramp = scene_texture(scene, "ramp")
    color = np.zeros(f.epos.shape)
    label = np.zeros(len(f.epos), np.int64)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for l, n, v, h, ia, id_, is_ in light_vectors(scene, f.epos, f.enorm):
            u = np.nan_to_num(np.maximum(dot(l, n), 0.0))
            uv = np.stack([u, np.full(len(u), 0.5)], axis=1)
            band = f.sample(ramp, uv)[:, :3]  # no derivatives: the ramp has no mipmaps
            lobe = spec_pow(np.maximum(dot(n, h), 0.0), shininess(m), pow_error)
            highlight = (lobe >= 0.5).astype(np.float64)  # step(0.5, x) = x < 0.5 ? 0 : 1
            color += ka * ia + kd * id_ * band + ks * is_ * highlight[:, None]
            # the ramp colour read and the step, per light (int64 arithmetic wraps: a collision needs 2^63 luck)
            label = label * 1_000_003 + texel_label(ramp, uv) * 2 + highlight.astype(np.int64)
    return color, label
