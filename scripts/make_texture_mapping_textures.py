"""Write the PNG textures of the texture_mapping and toon_ramp assignments
(assignments/textures/texture_mapping/, assignments/textures/toon_ramp/).

Run once; the PNGs are committed and the script stays so anyone can see how they were made
and make them again (the output is byte-for-byte the same: a fixed seed, no timestamps).

    .venv/bin/python scripts/make_texture_mapping_textures.py

(scripts/make_textures.py makes the normal maps and the cube map of bump_mapping and environment_map.)

Each image is designed so a family of mistakes shows (docs/accuracy.md), and with no feature narrower
than two texels: a one-texel line or dot is an extremum a half-pixel shift of the raster can lift
above its neighbours, which a driver-tolerant comparison must not mistake for an error:

- ``bricks_albedo.png`` (64², sRGB colours): bricks wider than tall (u and v swapped shows), moss
  growing from the bottom rows (v flipped shows), mid-tone colours where a doubled or missing sRGB
  decode moves them most;
- ``bricks_specular.png`` (64², linear grey): a gloss value per brick, dull mortar (a specular map
  ignored, or multiplied into the diffuse term, shows in the highlight);
- ``uv_grid.png`` (32², sRGB colours): 4 × 4 cells, hue along u, brightness along v, a white bar on
  each cell's top edge and a dark block in its lower left corner (any flip, swap, scale or offset of
  the texture coordinates moves them);
- ``ramp_warm.png`` (16 × 3) and ``ramp_cool.png`` (8 × 3), toon ramps: the middle row holds the bands
  (sampled at v = 0.5), of unequal widths so an equal-width floor() is not the same; the top and
  bottom rows hold other colours so a lookup off v = 0.5 shows.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

OUT = Path(__file__).resolve().parent.parent / "assignments" / "textures"


def _save(name: str, rgb: np.ndarray) -> None:
    """rgb: float (h, w, 3) in [0, 1], rows top to bottom (row 0 is v = 1 in the grader)."""
    u8 = np.round(np.clip(rgb, 0.0, 1.0) * 255.0).astype(np.uint8)
    (OUT / name).parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(u8).save(OUT / name, optimize=False)
    print(f"wrote {OUT / name} ({u8.shape[1]}×{u8.shape[0]})")


def _smooth_noise(rng, h: int, w: int, cells: int) -> np.ndarray:
    """Value noise in [-1, 1], bilinear between a coarse random grid (tileable): no texel-to-texel jumps."""
    grid = rng.uniform(-1.0, 1.0, (cells, cells))
    y = np.arange(h) * cells / h
    x = np.arange(w) * cells / w
    y0, x0 = np.floor(y).astype(int), np.floor(x).astype(int)
    fy, fx = (y - y0)[:, None], (x - x0)[None, :]
    g = lambda j, i: grid[np.ix_(j % cells, i % cells)]  # noqa: E731
    return ((1 - fy) * (1 - fx) * g(y0, x0) + (1 - fy) * fx * g(y0, x0 + 1)
            + fy * (1 - fx) * g(y0 + 1, x0) + fy * fx * g(y0 + 1, x0 + 1))


def _brick_layout(size: int = 64, rows: int = 8, per_row: int = 4, mortar: int = 2):
    """(brick id per texel, mortar mask): rows of bricks, every other row offset by half a brick."""
    h = w = size
    bh, bw = h // rows, w // per_row
    y, x = np.mgrid[0:h, 0:w]
    row = y // bh
    shifted = (x + (row % 2) * (bw // 2)) % w
    col = shifted // bw
    ids = row * per_row + col
    mortar_mask = ((y % bh) < mortar) | ((shifted % bw) < mortar)
    return ids, mortar_mask, row


def bricks(rng) -> tuple[np.ndarray, np.ndarray]:
    ids, mortar, row = _brick_layout()
    n = ids.max() + 1
    base = np.array([0.62, 0.30, 0.20])
    tint = base * (1.0 + rng.uniform(-0.18, 0.18, (n, 1))) + rng.uniform(-0.04, 0.04, (n, 3))
    albedo = tint[ids]
    albedo *= 1.0 + 0.05 * _smooth_noise(rng, 64, 64, 8)[..., None]
    albedo = np.where(mortar[..., None], np.array([0.78, 0.75, 0.68]), albedo)
    # moss from the bottom: the lower half of the PNG (its bottom = v near 0), strongest at the bottom edge
    y = np.arange(64)[:, None]
    moss = np.clip((y - 34.0) / 30.0, 0.0, 1.0)[..., None] ** 1.2
    albedo = albedo * (1 - 0.85 * moss) + 0.85 * moss * np.array([0.35, 0.62, 0.20])
    gloss = np.clip(0.2 + rng.uniform(0.0, 0.7, n), 0.0, 1.0)[ids]
    gloss = np.where(mortar, 0.04, gloss) * (1 - 0.8 * moss[..., 0])  # moss is dull
    return albedo, np.repeat(gloss[..., None], 3, axis=2)


def uv_grid() -> np.ndarray:
    size, cells = 32, 4
    c = size // cells
    y, x = np.mgrid[0:size, 0:size]
    i, j = x // c, (size - 1 - y) // c  # j counts cells from the bottom (v = 0) up
    hue = i / cells
    value = 0.45 + 0.15 * j
    # hue -> rgb (a simple hexcone)
    h6 = hue * 6.0
    k = np.stack([(5 + h6) % 6, (3 + h6) % 6, (1 + h6) % 6], axis=-1)
    rgb = value[..., None] * (1 - 0.65 * np.clip(np.minimum(k, 4 - k), 0, 1))
    ly, lx = y % c, x % c
    rgb = np.where(((ly < 2) & (lx >= 2))[..., None], 0.95, rgb)  # white bar along each cell's top edge
    rgb = np.where(((ly >= 4) & (ly < 7) & (lx < 3))[..., None], 0.08, rgb)  # dark block, lower left
    return rgb


def ramp(widths, colors, top, bottom) -> np.ndarray:
    """A toon ramp 3 rows high: top row, the bands (middle row: v = 0.5), bottom row."""
    middle = np.concatenate([np.repeat(np.array([c], float), w_, axis=0) for w_, c in zip(widths, colors)])
    n = len(middle)
    top_row = np.linspace(top[0], top[1], n)
    bottom_row = np.linspace(bottom[0], bottom[1], n)
    return np.stack([top_row, middle, bottom_row])


def main() -> None:
    rng = np.random.default_rng(12)
    albedo, gloss = bricks(rng)
    _save("texture_mapping/bricks_albedo.png", albedo)
    _save("texture_mapping/bricks_specular.png", gloss)
    _save("texture_mapping/uv_grid.png", uv_grid())
    _save("toon_ramp/ramp_warm.png", ramp(
        (6, 4, 4, 2),
        [(0.16, 0.10, 0.30), (0.45, 0.33, 0.55), (0.82, 0.62, 0.50), (1.0, 0.93, 0.80)],
        top=((0.2, 0.9, 0.9), (0.9, 0.9, 0.2)), bottom=((0.9, 0.9, 0.9), (0.1, 0.1, 0.1))))
    _save("toon_ramp/ramp_cool.png", ramp(
        (3, 3, 2),
        [(0.08, 0.18, 0.25), (0.30, 0.55, 0.60), (0.85, 0.95, 0.90)],
        top=((1.0, 0.3, 0.3), (0.3, 0.3, 1.0)), bottom=((0.6, 0.6, 0.1), (0.1, 0.6, 0.6))))


if __name__ == "__main__":
    main()
