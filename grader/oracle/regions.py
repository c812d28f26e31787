"""Where a scene's reference is ambient, diffuse or highlight: the map behind "what the render shows".

The diagnosis (grader/appearance.py) names what a failing render shows (too bright, too dark, the
wrong hue, a highlight too large, too small or moved) per region of the reference. The regions come
from the lighting model's own terms, evaluated per covered pixel by the oracle's pipeline (the
scene's lights and material, no GLSL), so this module is instructor-only like the rest of the oracle:
``grader calibrate --write-mistakes`` stores the map beside the known-mistake renders
(``reference/mistakes/<assignment>/_regions/<render>.png``) and the grader only reads it.

Per covered pixel, with a, d and s the ambient, diffuse and specular terms summed over the scene's
lights (per channel, as the model writes them) and Y(x) = 0.2126 R + 0.7152 G + 0.0722 B:

- **highlight**: Y(s) ≥ Y(d) and Y(s) ≥ HIGHLIGHT_MIN: the specular term dominates;
- **diffuse**: Y(d) ≥ DIFFUSE_MIN and Y(s) ≤ Y(d) / 4: the diffuse term clearly dominates;
- **ambient**: Y(d) < DARK and Y(s) < DARK: only the ambient term shows (the side away from every light);
- anything else (the blend between them) and a pixel next to the silhouette belongs to no region.

The stored PNG is RGBA: RGB the base colour a + d (clamped to [0, 1], 8-bit: what the render would be
without its specular term) and A the region (REGION_CODES, 85 apart so the map can be looked at).
"""

from __future__ import annotations

import numpy as np

from ..appearance import AMBIENT, DIFFUSE, HIGHLIGHT, LUMA, NONE, REGION_CODES
from ..course.model import Scene
from .models.common import colours, dot, light_vectors, shininess
from .raster import pipeline

HIGHLIGHT_MIN = 16.0 / 255.0  # a specular term below this is within a few codes of nothing
DIFFUSE_MIN = 16.0 / 255.0
DARK = 2.0 / 255.0  # a term under two codes does not show
# the lighting models whose terms are written out here: the Blinn-Phong family (Phong's r·v lobe
# beside Blinn's n·h); any other gets no map, and its failing scenes no description
BLINN = ("blinn_phong", "multi_light", "moving_light")
PHONG = ("phong",)
MODELS = BLINN + PHONG


def terms(scene: Scene, epos: np.ndarray, enorm: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(ambient, diffuse, specular), each (n, 3), of fragments at ``epos`` with normal ``enorm``, summed
    over the scene's lights as the model sums them (grader/oracle/models/blinn_phong.py, phong.py)."""
    ka, kd, ks = colours(scene.material)
    s = shininess(scene.material)
    ambient, diffuse, specular = (np.zeros(epos.shape) for _ in range(3))
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for l, n, v, h, ia, id_, is_ in light_vectors(scene, epos, enorm):
            ln = dot(l, n)
            if scene.lighting_model in PHONG:
                base = dot(2.0 * ln[:, None] * n - l, v)
            else:
                base = dot(n, h)
            ambient += ka * ia
            diffuse += np.maximum((kd * id_) * ln[:, None], 0.0)
            specular += (ks * is_) * np.power(np.maximum(base, 0.0), s)[:, None]
    return ambient, diffuse, np.nan_to_num(specular)


def region_map(scene: Scene, mesh=None) -> np.ndarray | None:
    """The scene's map as an RGBA uint8 (h, w, 4) image, rows top to bottom like the references; None
    where the scene's lighting model is not one of :data:`MODELS`."""
    if scene.lighting_model not in MODELS:
        return None
    if mesh is None:
        from ..draw import mesh_for

        mesh = mesh_for(scene)
    r = pipeline(scene, mesh)
    a, d, s = terms(scene, r.fragments.epos, r.fragments.enorm)
    yd, ys = d @ LUMA, s @ LUMA
    region = np.full(len(yd), NONE, np.int64)
    region[(ys >= yd) & (ys >= HIGHLIGHT_MIN)] = HIGHLIGHT
    region[(yd >= DIFFUSE_MIN) & (ys <= yd / 4.0)] = DIFFUSE
    region[(yd < DARK) & (ys < DARK)] = AMBIENT
    width, height = scene.resolution
    out = np.zeros((height, width, 4), np.uint8)
    base = np.clip(a + d, 0.0, 1.0)
    out[r.covered, :3] = np.round(base * 255.0).astype(np.uint8)
    codes = np.zeros((height, width), np.uint8)
    codes[r.covered] = np.array([REGION_CODES[k] for k in (NONE, AMBIENT, DIFFUSE, HIGHLIGHT)], np.uint8)[region]
    # a pixel next to the silhouette may be covered in one render and not the other: no region
    covered = r.covered
    inner = covered.copy()
    inner[1:] &= covered[:-1]
    inner[:-1] &= covered[1:]
    inner[:, 1:] &= covered[:, :-1]
    inner[:, :-1] &= covered[:, 1:]
    codes[~inner] = REGION_CODES[NONE]
    out[..., 3] = codes
    return out[::-1].copy()  # GL window rows run bottom to top; images here run top to bottom
