"""Textures an assignment declares: PNG files and procedural images, as RGBA8 pixels plus sampler settings.

A texture is declared under ``textures:`` (at the assignment level, or per scene to
override one) and bound by a ``sampler2D``/``samplerCube`` uniform whose value is
``textures.NAME`` (docs/assignments.md)::

    textures:
      checker: {file: textures/checker.png, wrap: repeat, filter: linear, mipmaps: true, srgb: false}
      bands: {procedural: ramp, size: [4, 1], colors: [[0.1, 0.1, 0.3], [0.3, 0.3, 0.6], [0.7, 0.7, 0.9], [1, 1, 1]]}
      sky: {cube: {px: sky/px.png, nx: sky/nx.png, py: sky/py.png, ny: sky/ny.png, pz: sky/pz.png, nz: sky/nz.png}}

Procedural textures: ``checker`` (cells of two colours), ``ramp`` (piecewise-constant
bands along u: a toon ramp), ``gradient`` (linear between colours along u or v), ``bumps``
(a tangent-space normal map of a grid of domes, RGB = n·0.5 + 0.5) and, for cube maps,
``sky`` (a gradient from ground to zenith with a distinct hue on every face, so a wrong
lookup direction shows). Pure: no GL; :mod:`grader.gl` uploads what :class:`Texture`
holds, once per worker (keyed by :attr:`Texture.digest`), and the oracle samples the same
pixels. Its identity (:meth:`Texture.canonical`: the PNG files' bytes, or the procedural
parameters, and every setting) enters the reference hash and the cache keys.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass

import numpy as np

WRAPS = ("repeat", "clamp")
FILTERS = ("nearest", "linear")
PROCEDURAL_2D = ("checker", "ramp", "gradient", "bumps")
PROCEDURAL_CUBE = ("sky",)
CUBE_FACES = ("px", "nx", "py", "ny", "pz", "nz")  # GL's order: +x, -x, +y, -y, +z, -z
MAX_TEXTURE_SIZE = 2048  # per side: far above what these exercises need, far below any GL limit


class TextureError(ValueError):
    """A texture that cannot be made; the message says why (the YAML reader adds file:line)."""


@dataclass(frozen=True, eq=False)  # pixels are an array: compared and hashed by identity
class Texture:
    kind: str  # "2d" | "cube"
    pixels: np.ndarray  # uint8 (h, w, 4), or (6, s, s, 4) for a cube map, rows top to bottom as in the PNG
    wrap: str = "repeat"
    filter: str = "linear"
    mipmaps: bool = False
    srgb: bool = False
    source: str = ""  # what it was made from, in words (the report and the handout)
    # what identifies it as declared: the PNG files' sha256, or the procedural kind and its parameters
    # as the YAML gives them ("" for pixels made in code: they are then their own identity)
    declared: str = ""

    @property
    def digest(self) -> str:
        """The pixels and settings: what a worker uploads and samples once (its in-process caches' key)."""
        h = hashlib.sha256(json.dumps([self.kind, self.wrap, self.filter, self.mipmaps, self.srgb,
                                       list(self.pixels.shape)]).encode())
        h.update(np.ascontiguousarray(self.pixels).tobytes())
        return h.hexdigest()

    def describe(self) -> str:
        shape = self.pixels.shape
        size = f"{shape[2]}×{shape[1]} ×6" if self.kind == "cube" else f"{shape[1]}×{shape[0]}"
        flags = [self.filter, self.wrap] + (["mipmaps"] if self.mipmaps else []) + (["sRGB"] if self.srgb else [])
        return f"{self.source} ({size}, {', '.join(flags)})"

    def canonical(self) -> dict:
        """The texture's identity (a scene's reference hash): its settings and its declaration, never pixels
        computed from floats (a procedural texture's last bits may differ between CPUs, as numpy's kernels do);
        pixels made in code are their own identity."""
        if not self.declared:
            return {"kind": self.kind, "digest": self.digest}
        return {"kind": self.kind, "declared": self.declared, "wrap": self.wrap, "filter": self.filter,
                "mipmaps": self.mipmaps, "srgb": self.srgb}


def _to_u8(rgb: np.ndarray) -> np.ndarray:
    rgb = np.clip(np.asarray(rgb, np.float64), 0.0, 1.0)
    rgba = np.concatenate([rgb, np.ones(rgb.shape[:-1] + (1,))], axis=-1) if rgb.shape[-1] == 3 else rgb
    return np.round(rgba * 255.0).astype(np.uint8)


def _grid(w: int, h: int):
    """Texel-centre coordinates (u, v) in [0, 1], rows top to bottom (v = 1 on the first row)."""
    u = (np.arange(w) + 0.5) / w
    v = 1.0 - (np.arange(h) + 0.5) / h
    return np.meshgrid(u, v)


def checker(w: int, h: int, cells: int, colors) -> np.ndarray:
    u, v = _grid(w, h)
    odd = (np.floor(u * cells) + np.floor(v * cells)) % 2 == 1
    c0, c1 = (np.asarray(c, np.float64)[:3] for c in colors[:2])
    return _to_u8(np.where(odd[..., None], c1, c0))


def ramp(w: int, h: int, colors) -> np.ndarray:
    """Bands of equal width along u, one per colour (a toon ramp: sample it at u = l·n)."""
    u, _ = _grid(w, h)
    c = np.asarray([np.asarray(x, np.float64)[:3] for x in colors])
    k = np.minimum((u * len(c)).astype(int), len(c) - 1)
    return _to_u8(c[k])


def gradient(w: int, h: int, colors, direction: str) -> np.ndarray:
    u, v = _grid(w, h)
    t = u if direction == "u" else v
    c = np.asarray([np.asarray(x, np.float64)[:3] for x in colors])
    pos = t * (len(c) - 1)
    k = np.minimum(np.floor(pos).astype(int), len(c) - 2)
    f = (pos - k)[..., None]
    return _to_u8(c[k] * (1 - f) + c[k + 1] * f)


def bumps(w: int, h: int, cells: int, height: float) -> np.ndarray:
    """A tangent-space normal map of a grid of round domes: n = normalize(-dh/du, -dh/dv, 1), stored n·0.5 + 0.5."""
    u, v = _grid(w, h)
    fu, fv = (u * cells) % 1.0 - 0.5, (v * cells) % 1.0 - 0.5
    r2 = fu * fu + fv * fv
    inside = r2 < 0.16  # domes of radius 0.4 cell
    # h = height * (0.16 - r2) inside, in cell units: dh/dfu = -2 * height * fu
    dhdu = np.where(inside, -2.0 * height * fu, 0.0)
    dhdv = np.where(inside, -2.0 * height * fv, 0.0)
    n = np.stack([-dhdu, -dhdv, np.ones_like(u)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return _to_u8(n * 0.5 + 0.5)


def sky(size: int) -> np.ndarray:
    """Six faces of a sky box: ground below, zenith above, a hue per horizontal direction."""
    faces = []
    hues = {"px": (0.9, 0.4, 0.3), "nx": (0.3, 0.8, 0.4), "pz": (0.3, 0.5, 0.9), "nz": (0.8, 0.7, 0.2)}
    s, t = np.meshgrid((np.arange(size) + 0.5) / size * 2 - 1, (np.arange(size) + 0.5) / size * 2 - 1)
    for face in CUBE_FACES:
        # the direction each texel of the face looks along (GL's cube-map face conventions, §8.13)
        axes = {"px": (np.ones_like(s), -t, -s), "nx": (-np.ones_like(s), -t, s), "py": (s, np.ones_like(s), t),
                "ny": (s, -np.ones_like(s), -t), "pz": (s, -t, np.ones_like(s)), "nz": (-s, -t, -np.ones_like(s))}[face]
        d = np.stack(axes, axis=-1)
        d /= np.linalg.norm(d, axis=-1, keepdims=True)
        up = d[..., 1:2]
        ground, zenith = np.array([0.25, 0.2, 0.15]), np.array([0.95, 0.95, 1.0])
        horizon = np.zeros(d.shape)
        for name, hue in hues.items():
            axis = {"px": (1, 0, 0), "nx": (-1, 0, 0), "pz": (0, 0, 1), "nz": (0, 0, -1)}[name]
            weight = np.clip(d @ np.asarray(axis, np.float64), 0, None)[..., None] ** 2
            horizon += weight * np.asarray(hue)
        color = np.where(up > 0, horizon * (1 - up) + zenith * up, horizon * (1 + up) - ground * up)
        faces.append(_to_u8(color))
    return np.stack(faces)


def procedural(kind: str, params: dict) -> np.ndarray:
    """The pixels of a procedural texture; ``params`` as the YAML gives them (checked by the reader)."""
    if kind == "sky":
        return sky(int(params.get("size", 64)))
    w, h = params.get("size", (64, 64) if kind != "ramp" else (len(params.get("colors", ())) or 4, 1))
    w, h = int(w), int(h)
    if kind == "checker":
        return checker(w, h, int(params.get("cells", 8)),
                       params.get("colors", ((0.9, 0.9, 0.9), (0.15, 0.2, 0.45))))
    if kind == "ramp":
        return ramp(w, h, params["colors"])
    if kind == "gradient":
        return gradient(w, h, params.get("colors", ((0, 0, 0), (1, 1, 1))), params.get("direction", "u"))
    if kind == "bumps":
        return bumps(w, h, int(params.get("cells", 8)), float(params.get("height", 1.0)))
    raise TextureError(f"unknown procedural texture {kind!r}")
