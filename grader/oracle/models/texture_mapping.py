"""``texture_mapping``: the lecture's Blinn-Phong with its colours read from the scene's textures by name,
summed over the scene's lights: ``Ka·Ia·D + max(Kd·D·(l·n)·Id, 0) + Ks·S·Is·max(n·h, 0)^s``, D and S the
``diffuse`` and ``specular`` maps sampled at the fragment's uv with its per-quad derivatives."""

from __future__ import annotations

import numpy as np

from ...sampling import texel_label
from ...course.model import Scene
from ..raster import Fragments
from .common import colours, dot, light_vectors, scene_texture, shininess, spec_pow


def _nearest_label(texture, uv: np.ndarray) -> np.ndarray:
    """The texel value a nearest-filtered texture reads (its jumps are edges); 0 for a filtered one."""
    return texel_label(texture, uv) if texture.filter == "nearest" else np.zeros(len(uv), np.int64)


def shade(scene: Scene, f: Fragments, pow_error: int = 0):
    if f.uv is None:
        raise ValueError(f"{scene.assignment}/{scene.name}: texture_mapping needs a mesh with texture coordinates")
    m = scene.material
    ka, kd, ks = colours(m)
    diffuse_map, specular_map = scene_texture(scene, "diffuse"), scene_texture(scene, "specular")
    d = f.sample(diffuse_map)[:, :3]
    s = f.sample(specular_map)[:, :3]
    color = np.zeros(f.epos.shape)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for l, n, v, h, ia, id_, is_ in light_vectors(scene, f.epos, f.enorm):
            lobe = spec_pow(np.maximum(dot(n, h), 0.0), shininess(m), pow_error)
            color += ka * ia * d + np.maximum(kd * d * id_ * dot(l, n)[:, None], 0.0) + ks * s * is_ * lobe[:, None]
    label = _nearest_label(diffuse_map, f.uv) * (1 << 31) + _nearest_label(specular_map, f.uv)
    return color, label
