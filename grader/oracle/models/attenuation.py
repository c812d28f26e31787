"""``attenuation``: Blinn-Phong over point lights and spotlights with distance attenuation (grader.lighting)."""

from __future__ import annotations

import numpy as np

from ...course.model import Scene
from ..raster import Fragments
from .common import colours, dot, normalize, shininess, spec_pow


def shade(scene: Scene, f: Fragments, pow_error: int = 0):
    """The ``attenuation`` model (grader.lighting) per fragment, in eye space, from the scene's own lights.

    Blinn-Phong summed over the lights, each light's diffuse and specular terms multiplied by
    ``att = 1 / (kc + kl·d + kq·d²)`` (d the distance from the fragment to the light) and by the spot
    factor: 1 for ``spot_cutoff`` 180, ``(−l·s)^spot_exponent`` inside the cone ``−l·s ≥ cos(cutoff°)``
    and 0 outside it (s the unit spot direction moved to eye space by the view matrix). The ambient
    term is neither attenuated nor cut by the cone.

    ``label`` numbers which lights' cones hold the fragment (bit i for light i), so the oracle's edge
    map treats a cone's hard edge as a jump a sub-pixel shift may move.
    """
    view = scene.view_matrix
    m = scene.material
    ka, kd, ks = colours(m)
    specular_exponent = shininess(m)
    epos = f.epos
    n = normalize(f.enorm)
    v = normalize(-epos)
    color = np.zeros(epos.shape)
    label = np.zeros(epos.shape[0], np.int64)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for i, li in enumerate(scene.lights):
            fields = li.fields()
            pos = np.asarray(li.position, np.float64)
            if pos[3] != 1.0:
                raise ValueError(f"{scene.assignment}/{scene.name}: light {i} is directional; the attenuation "
                                 f"model's lights are point lights and spotlights (w = 1)")
            ia, id_, is_ = (np.asarray(fields[k], np.float64)[:3] for k in ("Ia", "Id", "Is"))
            kc, kl, kq = np.asarray(fields["attenuation"], np.float64).reshape(-1)[:3]
            to_light = (view @ pos)[:3] - epos
            d = np.linalg.norm(to_light, axis=1)
            l = to_light / d[:, None]
            att = 1.0 / (kc + kl * d + kq * d * d)
            cutoff = float(np.asarray(fields["spot_cutoff"], np.float64).reshape(-1)[0])
            spot: np.ndarray
            if cutoff == 180.0:
                spot = np.ones(len(epos))
            else:
                s = view[:3, :3] @ np.asarray(fields["spot_direction"], np.float64).reshape(-1)[:3]
                s = s / np.linalg.norm(s)
                c = -(l @ s)
                inside = c >= np.cos(np.radians(cutoff))
                exponent = float(np.asarray(fields["spot_exponent"], np.float64).reshape(-1)[0])
                spot = np.where(inside, spec_pow(np.maximum(c, 0.0), exponent, pow_error), 0.0)
                label |= inside.astype(np.int64) << i
            h = normalize(l + v)
            lobe = spec_pow(np.maximum(dot(n, h), 0.0), specular_exponent, pow_error)
            diffuse = np.maximum((kd * id_) * dot(l, n)[:, None], 0.0)  # max() per channel, as the solution
            color += ka * ia + (att * spot)[:, None] * (diffuse + (ks * is_) * lobe[:, None])
    return color, label
