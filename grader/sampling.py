"""Texture sampling for the float64 oracle: ``texture(sampler2D, uv)`` and ``texture(samplerCube, r)``
evaluated in NumPy the way GL defines them, with the implementation choices the GL specification
leaves open made the way Mesa's llvmpipe makes them.

The specification (OpenGL 4.5 core, §8.13–§8.17) fixes the filter formulas but leaves an
implementation free in how it approximates the level of detail (§8.14.1: "an implementation may
approximate the ideal ρ"), how it computes the derivatives (per 2×2 quad or per pixel) and how
precise the filter weights are. A reference that takes the ideal formulas literally differs from
llvmpipe by up to 5.9/255 under minification; one that makes llvmpipe's choices agrees bit for
bit on the texture fetch (docs/accuracy.md, "Texture sampling"). Both are here:

``exact=False`` (the default, what the oracle uses), measured against llvmpipe (Mesa 22.3.6) with
a shader that samples a random texture at coordinates computed from ``gl_FragCoord``:

* 8-bit textures (not sRGB) filter in fixed point: the coordinate is rounded to 1/256 of a texel
  (rint of the float32 product u·size·256: GL's coordinate is float32), the weights have 8 bits and
  each lerp rounds, ``a + ((b - a)·w + 128) >> 8`` (0 of 327,680 values differ, magnified and
  minified, repeat and clamp, power-of-two or not); :func:`undecided` marks the lookups whose
  coordinate lies so near a rounding boundary that GL's own float32 interpolation may round it
  the other way, and where that would change the result;
* the level of detail is one value per 2×2 quad (window coordinates, the quad's origin at even x
  and y): ∂uv/∂x = uv(x0 + 1, y0) − uv(x0, y0), ∂uv/∂y = uv(x0, y0 + 1) − uv(x0, y0) (the caller
  passes them; :func:`grader.oracle.render` does); ρ² = max(|∂uv/∂x|², |∂uv/∂y|²) in texels
  (float32); λ = ½·log2(ρ²) with log2 approximated piecewise linearly (exact at powers of two,
  below by up to 0.086); LINEAR_MIPMAP_LINEAR lerps levels ⌊λ⌋ and ⌊λ⌋+1 with an 8-bit weight
  ⌊256·fract(λ)⌋; NEAREST_MIPMAP_NEAREST takes level round(log2 ρ) (exact log);
* mipmaps are what glGenerateMipmap gives: each level a bilinear sample of the one above at its
  texel centres, with the same 8-bit lerps (bit-exact against the levels read back);
* sRGB textures are decoded texel by texel (exact formula; llvmpipe's polynomial is within
  0.30/255 of it) and filtered in float; their mipmaps are averaged in linear and stored as 8-bit
  sRGB again (within one sRGB code of llvmpipe's in 12 % of the texels of a random texture);
* cube maps filter in float, seamlessly (GL 4.5 §8.13.1: a footprint texel past a face's edge is
  read from the neighbouring face, a corner texel is the average of the three texels around it),
  which is what llvmpipe does in the context the grader opens.

``exact=True`` is the specification read literally: real-valued weights, λ = log2 ρ from the
derivatives given (the oracle then passes per-pixel analytic ones), the nearest level by
⌈λ + ½⌉ − 1. It stays available to measure what the implementation choices are worth.

References
----------
M. Segal, K. Akeley, "The OpenGL Graphics System: A Specification (Version 4.5, Core Profile)",
§8.13 (cube-map selection, seamless filtering), §8.14 (level of detail, filters), §8.24 (sRGB), 2016.
Mesa, src/gallium/auxiliary/gallivm/lp_bld_sample.c and lp_bld_sample_aos.c (llvmpipe's choices,
read to know what to measure; nothing is copied).
"""

from __future__ import annotations

import numpy as np

_F32 = np.float32


# --------------------------------------------------------------------------- sRGB

def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    """The sRGB decode GL applies to an sRGB texture's texels before filtering (§8.24)."""
    c = np.asarray(c, np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c: np.ndarray) -> np.ndarray:
    """The encode GL applies when it stores a linear value into an sRGB texel (§17.3.7)."""
    c = np.clip(np.asarray(c, np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


# --------------------------------------------------------------------------- texel fetch and filters

def _wrap_index(i: np.ndarray, size: int, wrap: str) -> np.ndarray:
    return np.mod(i, size) if wrap == "repeat" else np.clip(i, 0, size - 1)


def _fetch(level: np.ndarray, i: np.ndarray, j: np.ndarray, wrap: str) -> np.ndarray:
    h, w = level.shape[:2]
    return level[_wrap_index(j, h, wrap), _wrap_index(i, w, wrap)]


def _lerp8(a: np.ndarray, b: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """8-bit codes lerped with an 8-bit weight, rounded: a + ((b − a)·w + 128) >> 8."""
    return a + (((b - a) * weight[:, None] + 128) >> 8)


def _nearest(level: np.ndarray, uv: np.ndarray, wrap: str) -> np.ndarray:
    h, w = level.shape[:2]
    return _fetch(level, np.floor(uv[:, 0] * w).astype(np.int64), np.floor(uv[:, 1] * h).astype(np.int64), wrap)


SUBTEXEL_BITS = 8  # the filter weights' fractional bits (llvmpipe; NVIDIA documents the same for CUDA textures)
_ONE = 1 << SUBTEXEL_BITS
_HALF = _ONE // 2  # half a texel: texel centres lie at half-integers
UNDECIDED = 0.06  # of a 1/256 texel: how near a rounding boundary GL's float32 coordinate may fall on either side


def _scaled(x: np.ndarray, size: int) -> np.ndarray:
    """The coordinate in 1/256 texels, as GL's filter computes it: the float32 product (GL's coordinate is float32)."""
    return np.asarray(x, np.float32) * np.float32(size * _ONE)


def _fixed(f: np.ndarray) -> np.ndarray:
    """The 1/256-texel fixed-point coordinate the filter uses, minus half a texel: rint of the scaled coordinate."""
    return np.rint(f).astype(np.int64) - _HALF


def _other_rounding(f: np.ndarray) -> np.ndarray:
    """The other rounding of the scaled coordinate where it lies within UNDECIDED of a rounding boundary
    (elsewhere :func:`_fixed`'s own)."""
    fixed = np.rint(f).astype(np.int64)
    frac = f.astype(np.float64) - np.floor(f)
    other = np.where(f > fixed, fixed + 1, fixed - 1)  # rint rounds halves to even: compare with its result
    return np.where(np.abs(frac - 0.5) < UNDECIDED, other - _HALF, fixed - _HALF)


def _filter_fixed(codes: np.ndarray, s: np.ndarray, t: np.ndarray, wrap: str) -> np.ndarray:
    """Bilinear filtering of 8-bit codes at fixed-point coordinates (s, t): int64 codes, a lerp along u in
    each row rounded to the nearest code, then one along v, rounded again."""
    i0, j0, fs, ft = s >> SUBTEXEL_BITS, t >> SUBTEXEL_BITS, s & (_ONE - 1), t & (_ONE - 1)
    bottom = _lerp8(_fetch(codes, i0, j0, wrap), _fetch(codes, i0 + 1, j0, wrap), fs)
    top = _lerp8(_fetch(codes, i0, j0 + 1, wrap), _fetch(codes, i0 + 1, j0 + 1, wrap), fs)
    return _lerp8(bottom, top, ft)


def _bilinear_fixed(codes: np.ndarray, uv: np.ndarray, wrap: str) -> np.ndarray:
    """Bilinear filtering of 8-bit codes in 8.8 fixed point (llvmpipe's AoS path): int64 codes."""
    h, w = codes.shape[:2]
    return _filter_fixed(codes, _fixed(_scaled(uv[:, 0], w)), _fixed(_scaled(uv[:, 1], h)), wrap)


def _bilinear_float(values: np.ndarray, uv: np.ndarray, wrap: str) -> np.ndarray:
    """Bilinear filtering with real weights (§8.14.2, eq. 8.10: texel centres at half-integers)."""
    h, w = values.shape[:2]
    u, v = uv[:, 0] * w - 0.5, uv[:, 1] * h - 0.5
    i0, j0 = np.floor(u).astype(np.int64), np.floor(v).astype(np.int64)
    a, b = (u - i0)[:, None], (v - j0)[:, None]
    return ((1 - a) * (1 - b) * _fetch(values, i0, j0, wrap) + a * (1 - b) * _fetch(values, i0 + 1, j0, wrap)
            + (1 - a) * b * _fetch(values, i0, j0 + 1, wrap) + a * b * _fetch(values, i0 + 1, j0 + 1, wrap))


# --------------------------------------------------------------------------- mipmaps

def _texel_centres(w: int, h: int) -> np.ndarray:
    u, v = np.meshgrid((np.arange(w) + 0.5) / w, (np.arange(h) + 0.5) / h)
    return np.stack([u.ravel(), v.ravel()], axis=1)


def _next_level(codes: np.ndarray, srgb: bool) -> np.ndarray:
    """glGenerateMipmap's next level (uint8, same channel count): each texel a bilinear sample of
    this level at its centre, clamped (for a power-of-two size: the average of a 2×2 block)."""
    h, w = codes.shape[:2]
    h2, w2 = max(1, h // 2), max(1, w // 2)
    uv = _texel_centres(w2, h2)
    if not srgb:
        return _bilinear_fixed(codes.astype(np.int64), uv, "clamp").reshape(h2, w2, -1).astype(np.uint8)
    linear = _decoded(codes, True)
    mixed = _bilinear_float(linear, uv, "clamp").reshape(h2, w2, -1)
    encoded = np.concatenate([linear_to_srgb(mixed[..., :3]), mixed[..., 3:]], axis=-1)
    return np.rint(encoded * 255.0).astype(np.uint8)


def _decoded(codes: np.ndarray, srgb: bool) -> np.ndarray:
    """8-bit texels as float64 in [0, 1]; an sRGB texture's colour channels decoded to linear."""
    values = np.asarray(codes, np.float64) / 255.0
    if srgb:
        values = np.concatenate([srgb_to_linear(values[..., :3]), values[..., 3:]], axis=-1)
    return values


class _Levels:
    """A texture's levels in GL's memory order (row 0 is v near 0): 8-bit codes and float values."""

    def __init__(self, texture):
        rows = texture.pixels if texture.kind == "cube" else texture.pixels[::-1]
        codes = [np.ascontiguousarray(rows)]
        if texture.mipmaps and texture.kind != "cube":
            while max(codes[-1].shape[:2]) > 1:
                codes.append(_next_level(codes[-1], texture.srgb))
        self.codes = [c.astype(np.int64) for c in codes]
        self.values = [_decoded(c, texture.srgb) for c in codes]


_LEVELS: dict = {}


def levels(texture) -> _Levels:
    """The texture's mipmap chain (only level 0 without ``mipmaps``), built once per texture.

    Keyed by :attr:`Texture.digest` (the texels and settings), so a texture whose pixels were replaced
    in code (the oracle tests' wrong maps) never reads the original's levels."""
    key = texture.digest
    if key not in _LEVELS:
        if len(_LEVELS) > 64:  # a long run over many courses: keep memory bounded
            _LEVELS.clear()
        _LEVELS[key] = _Levels(texture)
    return _LEVELS[key]


# --------------------------------------------------------------------------- level of detail

def fast_log2(x: np.ndarray) -> np.ndarray:
    """log2 approximated piecewise linearly between powers of two (exact there): e + m − 1 for
    x = m·2^e, 1 ≤ m < 2; below the true value by at most 0.086 (llvmpipe's lp_build_fast_log2)."""
    m, e = np.frexp(np.asarray(x, np.float32))  # x = m·2^e with 0.5 ≤ m < 1
    return (e - 1).astype(np.float32) + (_F32(2.0) * m - _F32(1.0))


def level_of_detail(duv_dx: np.ndarray, duv_dy: np.ndarray, size, exact: bool = False):
    """(λ for a linear mipmap filter, λ for the nearest-level choice): float64 (n,) each.

    ρ is the larger of the two derivative vectors' lengths in texels (§8.14.1, eq. 8.7). The
    default evaluates it as llvmpipe does (float32 squares, ½·fast_log2(ρ²) for the linear mip
    filter, the exact log for the nearest level); ``exact`` takes log2 ρ in float64 for both.
    """
    w, h = size
    if exact:
        dx = np.asarray(duv_dx, np.float64) * (w, h)
        dy = np.asarray(duv_dy, np.float64) * (w, h)
        rho2 = np.maximum((dx * dx).sum(axis=1), (dy * dy).sum(axis=1))
        with np.errstate(divide="ignore"):
            lam = 0.5 * np.log2(rho2)
        return lam, lam
    dx = np.asarray(duv_dx, np.float32) * np.array([w, h], np.float32)
    dy = np.asarray(duv_dy, np.float32) * np.array([w, h], np.float32)
    rho2 = np.maximum(dx[:, 0] * dx[:, 0] + dx[:, 1] * dx[:, 1], dy[:, 0] * dy[:, 0] + dy[:, 1] * dy[:, 1])
    rho2 = np.maximum(rho2, np.float32(1e-30))
    with np.errstate(divide="ignore"):
        nearest = 0.5 * np.log2(rho2.astype(np.float64))
    return (_F32(0.5) * fast_log2(rho2)).astype(np.float64), nearest


# --------------------------------------------------------------------------- the entry points

def _one_level(lv: _Levels, k: int, uv: np.ndarray, filter: str, wrap: str, fixed: bool) -> np.ndarray:
    """Level k filtered at uv: int64 codes on the fixed-point path, float64 values otherwise."""
    if filter == "nearest":
        return _nearest(lv.codes[k] if fixed else lv.values[k], uv, wrap)
    return _bilinear_fixed(lv.codes[k], uv, wrap) if fixed else _bilinear_float(lv.values[k], uv, wrap)


def sample_2d(texture, uv: np.ndarray, duv_dx: np.ndarray | None = None, duv_dy: np.ndarray | None = None,
              exact: bool = False) -> np.ndarray:
    """``texture(sampler2D, uv)`` per fragment: (n, 4) float64 in [0, 1] (linear for an sRGB texture).

    Without mipmaps, or without derivatives, level 0 is filtered with the texture's filter. With
    them, λ ≤ 0 magnifies (the texture's filter on level 0); λ > 0 minifies: trilinear
    (LINEAR_MIPMAP_LINEAR) or the nearest level (NEAREST_MIPMAP_NEAREST), as the grader binds it.
    ``exact``: the specification's formulas with real weights (module docstring).
    """
    lv = levels(texture)
    uv = np.asarray(uv, np.float64).reshape(-1, 2)
    fixed = not (exact or texture.srgb)  # llvmpipe's 8-bit path: plain 8-bit texels, repeat or clamp
    out = _one_level(lv, 0, uv, texture.filter, texture.wrap, fixed).astype(np.float64)
    if len(lv.codes) > 1 and duv_dx is not None and duv_dy is not None:
        top = len(lv.codes) - 1
        h, w = lv.codes[0].shape[:2]
        lam_linear, lam_nearest = level_of_detail(duv_dx, duv_dy, (w, h), exact)
        if texture.filter == "nearest":
            minify = lam_nearest > (0.5 if exact else 0.0)
            lam = lam_nearest[minify]
            level = (np.ceil(lam + 0.5) - 1 if exact else np.rint(lam)).astype(np.int64)
            level = np.clip(level, 0, top)
            res = np.zeros((len(lam), out.shape[1]))
            for k in np.unique(level):
                sel = level == k
                res[sel] = _one_level(lv, k, uv[minify][sel], "nearest", texture.wrap, fixed)
        else:
            minify = lam_linear > 0.0
            lam = np.minimum(lam_linear[minify], top)
            base = np.floor(lam).astype(np.int64)
            frac = lam - base
            res = np.zeros((len(lam), out.shape[1]))
            for k in np.unique(base):
                sel = base == k
                uvk = uv[minify][sel]
                lo = _one_level(lv, k, uvk, "linear", texture.wrap, fixed)
                if k >= top:
                    res[sel] = lo
                    continue
                hi = _one_level(lv, k + 1, uvk, "linear", texture.wrap, fixed)
                if fixed:
                    res[sel] = _lerp8(lo, hi, np.floor(frac[sel] * 256.0).astype(np.int64))
                else:
                    res[sel] = lo + (hi - lo) * frac[sel][:, None]
        out[minify] = res
    return out / 255.0 if fixed else out  # GL's unorm conversion c / 255, correctly rounded


def undecided(texture, uv: np.ndarray) -> np.ndarray:
    """(n,) bool: the fragments whose level-0 lookup (:func:`sample_2d` without derivatives) GL's own
    float32 interpolation may round to the neighbouring 1/256 texel, where that changes the result.

    The filter's coordinate is rounded to 1/256 of a texel (module docstring); where the scaled
    coordinate lies within UNDECIDED of the boundary between two roundings, the oracle's float64
    coordinate and GL's float32 one may fall on either side, so one code there is not an error of
    either side (measured: the mismatching samples of the shipped normal-mapping scenes lie within
    0.04 of a boundary). Only the fixed-point bilinear filter is concerned: nothing is undecided for
    an sRGB or a nearest-filtered texture (its jumps are labelled by :func:`texel_label`).
    """
    uv = np.asarray(uv, np.float64).reshape(-1, 2)
    out = np.zeros(len(uv), bool)
    if texture.kind != "2d" or texture.srgb or texture.filter != "linear":
        return out
    codes = levels(texture).codes[0]
    h, w = codes.shape[:2]
    fs, ft = _scaled(uv[:, 0], w), _scaled(uv[:, 1], h)
    s, t, s2, t2 = _fixed(fs), _fixed(ft), _other_rounding(fs), _other_rounding(ft)
    near = np.nonzero((s2 != s) | (t2 != t))[0]
    if len(near):
        s, t, s2, t2 = s[near], t[near], s2[near], t2[near]
        decided = _filter_fixed(codes, s, t, texture.wrap)
        for ss, tt in ((s2, t), (s, t2), (s2, t2)):
            out[near] |= (_filter_fixed(codes, ss, tt, texture.wrap) != decided).any(axis=1)
    return out


def texel_index(texture, uv: np.ndarray) -> np.ndarray:
    """Which level-0 texel a nearest lookup reads (n,) int."""
    lv = levels(texture)
    h, w = lv.codes[0].shape[:2]
    uv = np.asarray(uv, np.float64).reshape(-1, 2)
    i = _wrap_index(np.floor(uv[:, 0] * w).astype(np.int64), w, texture.wrap)
    j = _wrap_index(np.floor(uv[:, 1] * h).astype(np.int64), h, texture.wrap)
    return j * w + i


def texel_label(texture, uv: np.ndarray) -> np.ndarray:
    """The value (packed RGBA codes) of the level-0 texel a nearest lookup reads, (n,) int: numbers the
    pieces of a nearest-filtered texture so the oracle's edge map knows where a sub-pixel shift may
    move a jump, and only there (neighbouring texels of one colour make no jump)."""
    codes = levels(texture).codes[0]
    flat = codes.reshape(-1, codes.shape[-1])
    packed = np.zeros(len(flat), np.int64)
    for c in range(flat.shape[1]):
        packed = packed * 256 + flat[:, c]
    return packed[texel_index(texture, uv)]


# cube-map faces in GL's order (+x −x +y −y +z −z): (s_c, t_c, m_a) from (x, y, z), GL 4.5 table 8.19,
# and back: the direction of face coordinates (s_c, t_c) on the unit cube
_FACE_COORDS = {0: lambda x, y, z: (-z, -y, x), 1: lambda x, y, z: (z, -y, x), 2: lambda x, y, z: (x, z, y),
                3: lambda x, y, z: (x, -z, y), 4: lambda x, y, z: (x, -y, z), 5: lambda x, y, z: (-x, -y, z)}
_FACE_DIRECTION = {0: lambda s, t: (1.0 + 0 * s, -t, -s), 1: lambda s, t: (-1.0 + 0 * s, -t, s),
                   2: lambda s, t: (s, 1.0 + 0 * s, t), 3: lambda s, t: (s, -1.0 + 0 * s, -t),
                   4: lambda s, t: (s, -t, 1.0 + 0 * s), 5: lambda s, t: (-s, -t, -1.0 + 0 * s)}


def select_face(r: np.ndarray):
    """(face (n,), s (n,), t (n,)) in [0, 1] for directions r (n, 3): the major axis, z on ties with
    x or y, then y over x (what llvmpipe does; ties are of measure zero); NaN (s, t) for a zero or
    non-finite direction."""
    ax = np.abs(r)
    axis = np.where((ax[:, 2] >= ax[:, 0]) & (ax[:, 2] >= ax[:, 1]), 2, np.where(ax[:, 1] >= ax[:, 0], 1, 0))
    positive = r[np.arange(len(r)), axis] >= 0
    face = axis * 2 + np.where(positive, 0, 1)
    s, t = np.zeros(len(r)), np.zeros(len(r))
    for f in range(6):
        sel = face == f
        if sel.any():
            sc, tc, ma = _FACE_COORDS[f](r[sel, 0], r[sel, 1], r[sel, 2])
            with np.errstate(invalid="ignore", divide="ignore"):
                s[sel], t[sel] = (sc / np.abs(ma) + 1) / 2, (tc / np.abs(ma) + 1) / 2
    return face, s, t


def _cube_texel(values: np.ndarray, face: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Texel (i, j) of ``face``, read from the neighbouring face where (i, j) lies past an edge
    (seamless, §8.13.1); past a corner, the average of the three texels that meet there."""
    size = values.shape[1]
    out = np.zeros((len(face), values.shape[-1]))
    out_i, out_j = (i < 0) | (i >= size), (j < 0) | (j >= size)
    inside = ~out_i & ~out_j
    out[inside] = values[face[inside], j[inside], i[inside]]
    one = out_i ^ out_j
    if one.any():
        out[one] = _across_edge(values, face[one], i[one], j[one])
    corner = out_i & out_j
    if corner.any():
        f, ci, cj = face[corner], i[corner], j[corner]
        ii, jj = np.clip(ci, 0, size - 1), np.clip(cj, 0, size - 1)
        out[corner] = (values[f, jj, ii] + _across_edge(values, f, ci, jj) + _across_edge(values, f, ii, cj)) / 3.0
    return out


def _across_edge(values: np.ndarray, face: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """A texel one step past one edge of ``face``: the texel of the neighbouring face its centre's
    direction falls on (the other coordinate keeps its texel: the shift is under half a texel)."""
    size = values.shape[1]
    s, t = (i + 0.5) / size * 2 - 1, (j + 0.5) / size * 2 - 1
    r = np.zeros((len(face), 3))
    for f in range(6):
        sel = face == f
        if sel.any():
            r[sel] = np.stack(_FACE_DIRECTION[f](s[sel], t[sel]), axis=1)
    nface, ns, nt = select_face(r)
    ni = np.clip(np.floor(ns * size).astype(np.int64), 0, size - 1)
    nj = np.clip(np.floor(nt * size).astype(np.int64), 0, size - 1)
    return values[nface, nj, ni]


def sample_cube(texture, direction: np.ndarray, exact: bool = False) -> np.ndarray:
    """``texture(samplerCube, r)`` per fragment, (n, 4) float64: the face of r's major axis and (s, t)
    per GL 4.5 table 8.19, level 0, filtered in float across face edges (seamless, §8.13.1).

    llvmpipe filters cube maps in float (not the 8-bit path), so ``exact`` changes nothing here; a
    cube map's mipmaps are not sampled (the level of detail of a cube lookup is not modelled: use
    cube maps where they are magnified). A zero or non-finite direction (a degenerate normal) gives
    NaN, which the oracle's comparison treats as black."""
    del exact
    lv = levels(texture)
    values = lv.values[0]  # (6, size, size, 4)
    size = values.shape[1]
    r = np.asarray(direction, np.float64).reshape(-1, 3)
    face, s, t = select_face(r)
    finite = np.isfinite(s) & np.isfinite(t)
    s, t = np.where(finite, s, 0.5), np.where(finite, t, 0.5)
    if texture.filter == "nearest":
        i = np.clip(np.floor(s * size).astype(np.int64), 0, size - 1)
        j = np.clip(np.floor(t * size).astype(np.int64), 0, size - 1)
        out = values[face, j, i]
    else:
        u, v = s * size - 0.5, t * size - 0.5
        i0, j0 = np.floor(u).astype(np.int64), np.floor(v).astype(np.int64)
        a, b = (u - i0)[:, None], (v - j0)[:, None]
        out = ((1 - a) * (1 - b) * _cube_texel(values, face, i0, j0)
               + a * (1 - b) * _cube_texel(values, face, i0 + 1, j0)
               + (1 - a) * b * _cube_texel(values, face, i0, j0 + 1)
               + a * b * _cube_texel(values, face, i0 + 1, j0 + 1))
    out[~finite] = np.nan
    return out
