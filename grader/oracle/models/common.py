"""What the oracle's lighting models share: vector helpers, the material and the lights as the
lecture's shaders read them, pow() at the edge of GLSL's precision, the scene's textures by name."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ...course.model import Material, Scene
from ...interface import light_direction


def normalize(v: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / np.linalg.norm(v, axis=-1, keepdims=True)


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def shininess(material: Material) -> float:
    """The material's specular exponent: the models with a highlight read it, and the assignment's
    lighting model makes it a required material field, so a loaded scene has it."""
    assert material.shininess is not None
    return float(material.shininess)


def colours(material: Material) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Ka, Kd, Ks) as float64 RGB."""
    ka, kd, ks = (np.asarray(x, np.float64)[:3] for x in (material.Ka, material.Kd, material.Ks))
    return ka, kd, ks


def light_vectors(scene: Scene, epos: np.ndarray, enorm: np.ndarray) -> Iterator[tuple[np.ndarray, ...]]:
    """Per scene light: (l, n, v, h, Ia, Id, Is) in eye space, as the lecture's shaders compute them. The
    light position is given in world space and moved to eye space by the view matrix; w = 0 is a direction
    (:func:`grader.interface.light_direction`, what ``light.direction_eye`` uploads)."""
    n = normalize(enorm)
    v = normalize(-epos)
    for li in scene.lights:
        pos, ia, id_, is_ = (np.asarray(x, np.float64) for x in (li.position, li.Ia, li.Id, li.Is))
        if pos[3] == 0.0:  # the uniforms' light.direction_eye: one computation (grader.interface.light_direction)
            l = np.broadcast_to(light_direction(pos, scene.view_matrix)[:3], epos.shape)
        else:
            l = normalize((scene.view_matrix @ pos)[:3] - epos)
        yield l, n, v, normalize(l + v), ia[:3], id_[:3], is_[:3]


def spec_pow(x: np.ndarray, y: float, error: int = 0) -> np.ndarray:
    """``pow(x, y)`` exactly (``error`` 0) or at the edge of what GLSL allows a driver (±1).

    GLSL 4.60 §4.7.1: pow is inherited from exp2(y·log2(x)); log2 has an absolute error
    below 2^-21 on [0.5, 2] and 3 ULP elsewhere, exp2 (3 + 2|t|) ULP. ``error`` +1 / -1
    pushes both the same way (the largest / smallest result a conforming driver may give).

    References
    ----------
    J. Kessenich, D. Baldwin, R. Rost, "The OpenGL Shading Language 4.60", §4.7.1, 2019.
    """
    exact = np.power(x, y)
    if not error:
        return exact
    ulp = 2.0 ** -23
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        lg = np.log2(x)
        lg_err = np.where((x >= 0.5) & (x <= 2.0), 2.0 ** -21, 3 * ulp * np.abs(lg))
        t = y * (lg + error * np.sign(y) * lg_err)
        out = np.exp2(t) * (1.0 + error * (3 + 2 * np.abs(t)) * ulp)
    return np.where(x > 0, out, exact)  # pow(0, y): the exact value, as llvmpipe gives


def scene_texture(scene: Scene, name: str):
    """The texture the scene's ``textures:`` names ``name`` (a model that reads its maps by name)."""
    textures = dict(scene.textures)
    if name not in textures:
        raise ValueError(f"{scene.assignment}/{scene.name}: lighting model {scene.lighting_model!r} reads the "
                         f"texture named {name!r}; the scene's 'textures:' has {sorted(textures) or 'none'}")
    return textures[name]


def only_texture(scene: Scene, kind: str):
    """The one texture of ``kind`` ("2d" | "cube") the scene binds to a sampler (the model's map, whatever its name)."""
    found = [t for _, _, t in scene.texture_bindings() if t.kind == kind]
    if len(found) != 1:
        raise ValueError(f"{scene.assignment}/{scene.name}: lighting model {scene.lighting_model!r} reads exactly one "
                         f"{'cube map' if kind == 'cube' else '2D texture'}; the scene binds {len(found)}")
    return found[0]
