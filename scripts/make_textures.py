#!/usr/bin/env python3
"""Write the PNG textures of the normal-mapping and environment-mapping assignments.

    .venv/bin/python scripts/make_textures.py   # rewrites assignments/textures/{bump_mapping,environment_map}/

The files are committed; this script says exactly how they were made, so an instructor can
change a parameter and regenerate them (then `grader reference build`: a changed PNG makes the
scenes' references stale, as their hash covers the texture's pixels).

* ``bump_mapping/bricks_normal.png`` (32 x 32): a tangent-space normal map (RGB = n * 0.5 + 0.5, the OpenGL
  convention: +y of the map along +v) of bricks in running bond, 4 courses of 2 bricks, with mortar
  joints of 45-degree bevels 2.5 texels wide round a flat bottom one texel wide. Two things make it a
  test: bricks are twice as long as they are tall and every other course is offset, so swapping the
  tangent and the bitangent (or flipping the bitangent) turns the pattern visibly; and the map is coarse,
  so a close-up magnifies it 5-6 times: between two texel centres the bilinear filter blends normals up
  to 45 degrees apart over several pixels, and a shader that does not normalise the perturbed normal
  draws wide dark bands there (14.3 % of the close-up's pixels fail; a 128 x 128 map with 3-texel
  bevels hid the mistake, 2.4 %). The joints are kept off the texture's edges (the box's edges) and the
  texels are supersampled: a crease on a silhouette, or a staircase of whole texels, is a sub-pixel
  feature that a driver's raster moves. Measured on the reference solution under a diagonal half-pixel
  jitter (the worst of python -m grader.robustness's perturbations): 1.23 % of the close-up's pixels
  failed with sharp V joints on the box's edges, 0.64 % with the joints moved off them, 0.52 % with
  these softer supersampled joints, 0.16 % once the scene no longer showed a face at a grazing angle.
* ``bump_mapping/domes_sphere.png`` (256 x 128, 16 x 8 domes) and ``domes_torus.png`` (256 x 96,
  16 x 6 domes): smooth round domes, h = height·cos²(π r / 2R) (no crease at the rim, unlike the
  procedural ``bumps``, so the filter draws them without a staircase), with as many cells along u
  and v as keep them round on a UV sphere (u spans twice the angle v does) and on the torus.
* ``bump_mapping/ripples_normal.png`` (16 x 16): two sine ripples across u, leaning up to 55 degrees, for
  the smooth cube. Its normals lean along the tangent almost everywhere, so a tangent that is not made
  perpendicular to the interpolated normal again (the cube's corner normals tilt it by up to 18
  degrees) turns them visibly; and it is coarse (8 texels a ripple, 39 degrees between neighbours),
  so the filter's blends are up to 6 % short over broad bands (the hidden scene uses it too).
* ``environment_map/room/{px,nx,py,ny,pz,nz}.png`` (64 x 64 each): a cube map of a room seen from its centre, in
  GL's face order and orientation (§8.13, table 8.19): a warm floor, a pale ceiling, four walls of
  different colours, a bright window on the +x wall and a dark doorway on the -z wall, with every
  transition softened over a few texels (a sharp edge would move by a whole texel under a
  sub-pixel change of the raster). A reflection looked up in the wrong frame shows the wrong wall.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "assignments" / "textures"


def to_png(rgb: np.ndarray, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.round(np.clip(rgb, 0.0, 1.0) * 255.0).astype(np.uint8)).save(path, optimize=True)


def bricks_normal(size: int = 32, courses: int = 4, per_course: int = 2, bevel: float = 2.5,
                  slope_degrees: float = 45.0, mortar: float = 1.0, offset: tuple = (4.0, 4.0),
                  samples: int = 4) -> np.ndarray:
    """(size, size, 3) in [0, 1], rows top to bottom (row 0 is v = 1, as the grader reads PNGs).

    Each texel is the normalised mean of samples x samples normals inside it, so the mitred corners'
    diagonals are not a staircase of whole texels. ``offset`` (texels) moves the pattern so that the
    texture's edges, which are the box's edges, cross bricks rather than joints: a joint's crease on a
    silhouette is a sub-pixel feature a driver's raster moves (figures in the module's docstring).
    """
    sub = (np.arange(size * samples) + 0.5) / samples   # sub-texel centres, in texels
    u, v = np.meshgrid(sub + offset[0], size - sub + offset[1])  # row 0 is the top (v = 1)
    course_h = size / courses
    brick_w = size / per_course
    row = np.floor(v / course_h)
    shift = np.where(row % 2 == 1, brick_w / 2.0, 0.0)   # running bond: every other course offset
    fu = np.mod(u + shift, brick_w)              # position inside the brick
    fv = np.mod(v, course_h)
    # distance to each of the four edges; the nearest one decides the bevel's direction (mitred corners)
    dists = np.stack([fu, brick_w - fu, fv, course_h - fv])
    directions = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])  # uphill, away from that edge
    nearest = np.argmin(dists, axis=0)
    d = np.min(dists, axis=0)
    on_bevel = (d >= mortar / 2.0) & (d < mortar / 2.0 + bevel)  # a flat mortar bottom, then the bevel
    grad = np.where(on_bevel[..., None], directions[nearest] * np.tan(np.radians(slope_degrees)), 0.0)
    n = np.dstack([-grad[..., 0], -grad[..., 1], np.ones_like(u)])
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    n = n.reshape(size, samples, size, samples, 3).mean(axis=(1, 3))
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return n * 0.5 + 0.5


def domes_normal(width: int, height: int, cells_u: int, cells_v: int, radius: float = 0.42,
                 bump: float = 0.3) -> np.ndarray:
    """(height, width, 3) in [0, 1]: a grid of round domes, h = bump·cos²(π r / (2·radius)) in cell units."""
    u, v = np.meshgrid((np.arange(width) + 0.5) / width, 1.0 - (np.arange(height) + 0.5) / height)
    fu, fv = np.mod(u * cells_u, 1.0) - 0.5, np.mod(v * cells_v, 1.0) - 0.5
    r = np.hypot(fu, fv)
    k = np.pi / (2.0 * radius)
    # dh/dr = -bump·k·sin(2kr); the gradient is radial. In texture units (u, v) a cell is 1/cells wide,
    # but the map stores the slope per unit of surface: the cells are laid out to be square on the mesh.
    slope = np.where(r < radius, -bump * k * np.sin(2.0 * k * r), 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        gu, gv = np.where(r > 0, slope * fu / r, 0.0), np.where(r > 0, slope * fv / r, 0.0)
    n = np.dstack([-gu, -gv, np.ones_like(u)])
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return n * 0.5 + 0.5


def ripples_normal(width: int = 16, height: int = 16, periods: int = 2, lean_degrees: float = 55.0) -> np.ndarray:
    """(height, width, 3) in [0, 1]: h = A·sin(2π·periods·u) with the steepest slope tan(lean_degrees)."""
    u, _ = np.meshgrid((np.arange(width) + 0.5) / width, np.arange(height))
    gu = np.tan(np.radians(lean_degrees)) * np.cos(2.0 * np.pi * periods * u)
    n = np.dstack([-gu, np.zeros_like(gu), np.ones_like(gu)])
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return n * 0.5 + 0.5


def _smooth(edge0: float, edge1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def room_face(face: str, size: int = 64) -> np.ndarray:
    """One face of the room cube map: each texel coloured by the direction its centre looks along."""
    s, t = np.meshgrid((np.arange(size) + 0.5) / size * 2 - 1, (np.arange(size) + 0.5) / size * 2 - 1)
    one = np.ones_like(s)
    d = {"px": (one, -t, -s), "nx": (-one, -t, s), "py": (s, one, t), "ny": (s, -one, -t),
         "pz": (s, -t, one), "nz": (-s, -t, -one)}[face]
    d = np.stack(d, axis=-1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    walls = {  # the colour of the wall each horizontal direction faces
        (1, 0): (0.85, 0.55, 0.35), (-1, 0): (0.35, 0.6, 0.45), (0, 1): (0.4, 0.45, 0.8), (0, -1): (0.75, 0.7, 0.3)}
    colour = np.zeros(d.shape)
    weight = np.zeros(d.shape[:-1])
    for (ax, az), c in walls.items():
        w = np.clip(x * ax + z * az, 0.0, None) ** 4
        colour += w[..., None] * np.asarray(c)
        weight += w
    colour /= np.maximum(weight, 1e-9)[..., None]
    floor, ceiling = np.array([0.35, 0.22, 0.12]), np.array([0.92, 0.92, 0.88])
    down, up = _smooth(-0.45, -0.6, y), _smooth(0.45, 0.6, y)
    colour = colour * (1 - down - up)[..., None] + floor * down[..., None] + ceiling * up[..., None]
    # a bright window on the +x wall, a dark doorway on the -z wall: soft-edged rectangles
    hx = np.abs(np.where(x > 0, z / np.maximum(x, 1e-9), 9.0))
    vy = np.where(x > 0, y / np.maximum(x, 1e-9), 9.0)
    window = _smooth(0.5, 0.4, hx) * _smooth(0.55, 0.45, np.abs(vy - 0.1))
    colour = colour * (1 - window)[..., None] + np.array([1.0, 0.98, 0.9]) * window[..., None]
    hz = np.abs(np.where(z < 0, x / np.maximum(-z, 1e-9), 9.0))
    vz = np.where(z < 0, y / np.maximum(-z, 1e-9), 9.0)
    door = _smooth(0.35, 0.25, hz) * _smooth(0.1, 0.0, vz - 0.3) * (vz > -0.9)
    colour = colour * (1 - door)[..., None] + np.array([0.08, 0.06, 0.05]) * door[..., None]
    return colour


def main() -> None:
    to_png(bricks_normal(), OUT / "bump_mapping" / "bricks_normal.png")
    to_png(domes_normal(256, 128, 16, 8), OUT / "bump_mapping" / "domes_sphere.png")
    to_png(domes_normal(256, 96, 16, 6), OUT / "bump_mapping" / "domes_torus.png")
    to_png(ripples_normal(), OUT / "bump_mapping" / "ripples_normal.png")
    for face in ("px", "nx", "py", "ny", "pz", "nz"):
        to_png(room_face(face), OUT / "environment_map" / "room" / f"{face}.png")
    print(f"wrote {OUT / 'bump_mapping'}/*.png and {OUT / 'environment_map' / 'room'}/*.png")


if __name__ == "__main__":
    main()
