"""``cook_torrance``: physically based shading (grader.lighting), with the tone map and gamma the YAML declares.

GGX D, Smith-Schlick G (k for direct lights), Schlick F from h·v, a Lambert diffuse scaled by
(1 − F)(1 − metallic), point lights falling off as 1/d², an ambient term ambient·base_color; then
c = exposure·I tone-mapped (none, Reinhard or Narkowicz's ACES fit) and encoded as c^(1/gamma), all from
``scene.lighting_options``. Everything in float64, eye space, from the scene's own lights and material.
"""

from __future__ import annotations

import numpy as np

from ...lighting import CookTorranceModel
from ...course.model import Scene
from ..raster import Fragments
from .common import dot, normalize, spec_pow


def _field(fields: dict, name: str) -> np.ndarray:
    return np.asarray(fields[name], np.float64).reshape(-1)


def tone_map(c: np.ndarray, options: tuple, pow_error: int = 0) -> np.ndarray:
    """c = exposure·I through the declared tone map, then the gamma encoding (grader.lighting.TONE_MAPS)."""
    o = CookTorranceModel.options_of(options)
    c = o["exposure"] * c
    if o["tone_map"] == "reinhard":
        c = c / (1.0 + c)
    elif o["tone_map"] == "aces":
        c = np.clip(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0)
    if o["gamma"] != 1.0:
        c = spec_pow(np.maximum(c, 0.0), 1.0 / o["gamma"], pow_error)
    return c


def radiance(scene: Scene, epos: np.ndarray, enorm: np.ndarray) -> np.ndarray:
    """I before the tone map: (n, 3) float64."""
    m = scene.material.fields()
    base = _field(m, "base_color")[:3]
    metallic = float(_field(m, "metallic")[0])
    rough = float(_field(m, "roughness")[0])
    alpha2 = rough ** 4  # α = roughness², D uses α²
    k = (rough + 1.0) ** 2 / 8.0
    f0 = 0.04 * (1.0 - metallic) + base * metallic
    ambient = np.asarray(dict(scene.values)["ambient"], np.float64).reshape(-1)[:3]
    n = normalize(enorm)
    v = normalize(-epos)
    nv = np.maximum(dot(n, v), 0.0)
    color = np.broadcast_to(ambient * base, epos.shape).copy()
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for li in scene.lights:
            pos = np.asarray(li.position, np.float64)
            lpos = scene.view_matrix @ pos
            light = _field(li.fields(), "color")[:3]
            if pos[3] == 0.0:
                l = np.broadcast_to(normalize(lpos[:3]), epos.shape)
                rad = np.broadcast_to(light, epos.shape)
            else:
                to_light = lpos[:3] - epos
                d2 = dot(to_light, to_light)
                l = to_light / np.sqrt(d2)[:, None]
                rad = light[None, :] / d2[:, None]
            h = normalize(l + v)
            nl = np.maximum(dot(n, l), 0.0)
            nh = np.maximum(dot(n, h), 0.0)
            hv = np.clip(dot(h, v), 0.0, 1.0)
            denom = nh * nh * (alpha2 - 1.0) + 1.0
            d_term = alpha2 / (np.pi * denom * denom)
            g = (nl / (nl * (1.0 - k) + k)) * (nv / (nv * (1.0 - k) + k))
            fresnel = f0[None, :] + (1.0 - f0[None, :]) * ((1.0 - hv) ** 5)[:, None]
            spec = np.where(((nl > 0.0) & (nv > 0.0))[:, None],
                            (d_term * g)[:, None] * fresnel / (4.0 * nl * nv)[:, None], 0.0)
            kd = (1.0 - fresnel) * (1.0 - metallic)
            term = (kd * base / np.pi + spec) * rad * nl[:, None]
            color += np.where((nl > 0.0)[:, None], term, 0.0)
    return color


def shade(scene: Scene, f: Fragments, pow_error: int = 0):
    """The ``cook_torrance`` model per fragment: (colour (n, 3), label zeros: the model is smooth)."""
    return tone_map(radiance(scene, f.epos, f.enorm), scene.lighting_options, pow_error), np.zeros(f.epos.shape[0], np.int64)
