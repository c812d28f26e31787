"""PNG files in and out (Pillow). Images are float (h, w, 3) in [0, 1]; masks are bool (h, w).

Reference images are 8-bit RGBA PNGs: RGB is the quantised render, alpha is the coverage
mask (255 where the mesh covers the pixel). Lossless, viewable in any browser and handout.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np


def to_u8(image: np.ndarray) -> np.ndarray:
    """A float image in [0, 1] as uint8 (NaN as 0, clamped, rounded)."""
    return np.round(np.clip(np.nan_to_num(np.asarray(image, np.float64), nan=0.0), 0.0, 1.0) * 255.0).astype(np.uint8)


def to_rgba8(image: np.ndarray, coverage: np.ndarray | None = None) -> np.ndarray:
    rgb = to_u8(image)
    alpha = np.full(rgb.shape[:2], 255, np.uint8) if coverage is None else np.where(coverage, 255, 0).astype(np.uint8)
    return np.dstack([rgb, alpha])


def png_bytes(rgba_or_rgb: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba_or_rgb)).save(buf, format="PNG", optimize=False, compress_level=6)
    return buf.getvalue()


def write_png(path: Path, array_u8: np.ndarray) -> None:
    from .atomic import write_bytes

    write_bytes(Path(path), png_bytes(array_u8))


def _chunk(kind: bytes, data: bytes) -> bytes:
    import struct
    import zlib

    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def quick_png_bytes(rgb_u8: np.ndarray) -> bytes:
    """An RGB uint8 image as a PNG, for a picture that is only looked at (the report's panels): every row
    with the "Sub" filter (PNG 1.2, §6.3), zlib level 1. 3-4 times quicker than :func:`png_bytes` (2 against
    7-9 ms for a 256x256 render on this project's machine) for about 10 % more bytes; any decoder reads it."""
    import struct
    import zlib

    rgb = np.ascontiguousarray(rgb_u8, np.uint8)
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ValueError(f"an RGB image is (h, w, 3), not {rgb.shape}")
    h, w, _ = rgb.shape
    flat = rgb.reshape(h, 3 * w)
    rows = np.empty((h, 3 * w + 1), np.uint8)
    rows[:, 0] = 1  # filter type Sub: each byte minus the one a pixel before it (mod 256)
    rows[:, 1:4] = flat[:, :3]
    rows[:, 4:] = flat[:, 3:] - flat[:, :-3]
    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)  # 8 bits, truecolour, deflate, no interlace
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(rows.tobytes(), 1))
            + _chunk(b"IEND", b""))


def read_reference_codes(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(8-bit codes uint8 (h, w, 3), coverage bool (h, w)) from an RGBA reference PNG."""
    from PIL import Image

    with Image.open(path) as im:
        if im.mode != "RGBA":
            raise ValueError(f"{path}: reference images are RGBA PNGs (found mode {im.mode})")
        a = np.asarray(im)
    return a[..., :3], a[..., 3] >= 128


def read_reference_png(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(image float32 (h, w, 3) in [0, 1], coverage bool (h, w)) from an RGBA reference PNG."""
    codes, coverage = read_reference_codes(path)
    return codes.astype(np.float32) / np.float32(255.0), coverage
