"""The lighting models the grader knows by name: what an assignment's ``lighting_model`` buys.

An assignment is graded against its reference solution's images whatever it declares;
naming a model here adds what can only be said of a known formula: the handout prints
its formula, the float64 oracle (:mod:`grader.oracle`, instructor-only) can render the
scenes independently of GL, and ``grader stress`` knows the brightest value the model
can give and whether scaling a whole scene must leave the picture unchanged.

This is data about formulas; nothing in the grading core branches on a model's name.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LightingModel:
    name: str
    formula: tuple  # the handout's lines (with several lights the oracle sums the model over them)
    light_fields: tuple  # what every scene light must give (besides position)
    material_fields: tuple
    scene_uniforms: tuple = ()  # values each scene sets under ``uniforms:``
    scale_invariant: bool = True  # no attenuation: the scene scaled as a whole renders the same picture
    # per channel, every term is at most its colour product (n·l, n·h, r·v ≤ 1 and pow(x ≤ 1, s ≥ 0) ≤ 1,
    # a cel band or a step highlight ≤ 1): the sum over lights of Ka·Ia + Kd·Id + Ks·Is bounds a correct render
    bounded_by_terms: bool = True

    def brightest(self, scene) -> np.ndarray | None:
        """Per channel, the most a correct shader can output in ``scene``; None where unknown."""
        if not self.bounded_by_terms:
            return None
        m = scene.material
        total = np.zeros(3)
        for li in scene.lights:
            total += (np.multiply(m.Ka, li.Ia) + np.multiply(m.Kd, li.Id) + np.multiply(m.Ks, li.Is))[:3]
        return total


_PHONG_TERMS = ("Ia", "Id", "Is")
_MATERIAL = ("Ka", "Kd", "Ks", "shininess")

MODELS = {m.name: m for m in (
    LightingModel("blinn_phong", (
        "I = Ka·Ia + max(Kd·(l·n)·Id, 0) + Ks·Is·max(n·h, 0)^shininess",
        "h = normalize(l + v)",
    ), _PHONG_TERMS, _MATERIAL),
    LightingModel("phong", (
        "I = Ka·Ia + max(Kd·(l·n)·Id, 0) + Ks·Is·max(r·v, 0)^shininess",
        "r = reflect(-l, n)   (the mirror direction of l about n)",
    ), _PHONG_TERMS, _MATERIAL),
    LightingModel("cel", (
        "I = Ka·Ia + Kd·Id·floor(max(l·n, 0)·cel_levels) / cel_levels + Ks·Is·step(0.5, max(n·h, 0)^shininess)",
        "h = normalize(l + v)",
    ), _PHONG_TERMS, _MATERIAL, scene_uniforms=("cel_levels",)),
    LightingModel("multi_light", (
        "I = Σ_{i < num_lights} ( Ka·Ia[i] + max(Kd·(l_i·n)·Id[i], 0) + Ks·Is[i]·max(n·h_i, 0)^shininess )",
        "h_i = normalize(l_i + v); each light contributes its own ambient term",
    ), _PHONG_TERMS, _MATERIAL),
)}


def model(name: str | None) -> LightingModel | None:
    return MODELS.get(name) if name else None
