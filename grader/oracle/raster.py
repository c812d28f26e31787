"""The oracle's fixed-function pipeline: the scenes rasterised in float64 NumPy, no lighting model.

The pipeline the reference solutions run on GL, written out after the OpenGL 4.5 core
specification, from the same data (:meth:`grader.course.model.Scene.uniforms` and the mesh):

* vertex stage: eye-space position ``V·M·p``, eye-space normal ``(V·M)^-T n`` (3×3),
  clip position ``P·eye`` (§11.1 is the student's job; this is what the solution does);
* primitive clipping against the near plane and the x and y planes of the clip volume (§13.5,
  Sutherland–Hodgman; attributes are linear in clip space), the far plane per fragment
  (equivalent for w > 0);
* perspective division and the viewport transform (§13.8.1), depth range [0, 1];
* rasterisation (§14.6.1): a pixel is covered when its centre (x + ½, y + ½) lies inside
  the triangle, its vertices (after clipping) snapped to 1/256 pixel; centres exactly on an edge belong to the
  triangle whose left or bottom edge it is, so shared edges are drawn once (the tie rule is
  driver-defined: this is llvmpipe's into an FBO; the check treats edges shift-tolerantly);
* perspective-correct interpolation of the outputs (§14.6.1, eq. 14.9) and
  screen-linear interpolation of depth (eq. 14.10);
* the depth test ``GL_LESS`` against a 24-bit depth buffer cleared to 1, in draw order.

:func:`pipeline` runs it for a scene and hands each covered pixel's interpolated inputs
(:class:`Fragments`) to a lighting model (:mod:`grader.oracle.models`); textures are sampled by
GL's rules with llvmpipe's implementation choices where the specification leaves them open
(:mod:`grader.sampling`), at the per-quad derivatives GPUs take. grader/coverage.py uses the
stages alone (no lighting) for calibrate's coverage.

Triangles are rasterised all at once: every triangle's bounding-box pixels are expanded
into one array of candidate fragments (in chunks), tested with edge functions and
resolved by a sort on (pixel, depth, draw order).

References
----------
M. Segal, K. Akeley, "The OpenGL Graphics System: A Specification (Version 4.5, Core
Profile)", §13.5, §13.8, §14.6, 2016.
J. Pineda, "A parallel algorithm for polygon rasterization", SIGGRAPH 1988 (edge functions).
I. Sutherland, G. Hodgman, "Reentrant polygon clipping", CACM 17(1), 1974.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..sampling import sample_2d
from ..course.model import Scene

DEPTH_BITS = 24  # moderngl's depth_renderbuffer is GL_DEPTH_COMPONENT24
MAX_CANDIDATES = 1_000_000  # candidate fragments per chunk: ~150 MB peak at ~150 B each


# --------------------------------------------------------------------------- vertex stage

def vertex_stage(uniforms: dict, positions: np.ndarray, normals: np.ndarray):
    """(clip (n, 4), eye position (n, 3), eye normal (n, 3)), all float64, from the model, view and
    projection matrices (``uniforms``: those three by name)."""
    mv = np.asarray(uniforms["view_matrix"], np.float64) @ np.asarray(uniforms["model_matrix"], np.float64)
    p = np.asarray(positions, np.float64)
    eye = p @ mv[:3, :3].T + mv[:3, 3]
    normal_matrix = np.linalg.inv(mv[:3, :3]).T  # inverse transpose: normals stay perpendicular
    enorm = np.asarray(normals, np.float64) @ normal_matrix.T
    clip = np.c_[eye, np.ones(len(eye))] @ np.asarray(uniforms["projection_matrix"], np.float64).T
    return clip, eye, enorm


# the clip volume's planes as (a, b): inside where a·clip + b·w ≥ 0 (§13.5): near, then x and y (far is per fragment)
_NEAR = ((2, 1.0),)
_VIEW_VOLUME = ((2, 1.0), (0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0))


def clip_near(clip: np.ndarray, attrs: np.ndarray, order: np.ndarray, planes=_NEAR):
    """Clip triangles against planes of the clip volume: the near plane z_clip >= -w_clip by default,
    with ``planes=_VIEW_VOLUME`` also -w <= x, y <= w (what llvmpipe does before it snaps vertices).

    ``clip`` (t, 3, 4), ``attrs`` (t, 3, k), ``order`` (t,) draw order; triangles wholly
    inside pass through untouched, those straddling a plane become a fan of the clipped
    polygon (attributes linear in clip space) with the original draw order.
    """
    def distance(c, plane):
        axis, sign = plane
        return sign * c[..., axis] + c[..., 3]

    d = np.stack([distance(clip, p) for p in planes], axis=-1)  # (t, 3, planes)
    inside = d >= 0
    keep = inside.all(axis=(1, 2))
    outside_one_plane = np.all(~inside, axis=1).any(axis=1)  # wholly outside some plane: nothing to draw
    partial = np.nonzero(~keep & ~outside_one_plane)[0]
    out_c, out_a, out_o = [clip[keep]], [attrs[keep]], [order[keep]]
    for t in partial:  # rare (triangles reaching behind the camera or out of the viewport): a plain loop is clear
        poly_c, poly_a = list(clip[t]), list(attrs[t])
        for plane in planes:
            if not poly_c:
                break
            dist = [distance(c, plane) for c in poly_c]
            new_c, new_a = [], []
            for i in range(len(poly_c)):
                j = (i + 1) % len(poly_c)
                if dist[i] >= 0:
                    new_c.append(poly_c[i])
                    new_a.append(poly_a[i])
                if (dist[i] >= 0) != (dist[j] >= 0):
                    f = dist[i] / (dist[i] - dist[j])
                    new_c.append(poly_c[i] + f * (poly_c[j] - poly_c[i]))
                    new_a.append(poly_a[i] + f * (poly_a[j] - poly_a[i]))
            poly_c, poly_a = new_c, new_a
        for k in range(1, len(poly_c) - 1):
            out_c.append(np.array([[poly_c[0], poly_c[k], poly_c[k + 1]]]))
            out_a.append(np.array([[poly_a[0], poly_a[k], poly_a[k + 1]]]))
            out_o.append(np.array([order[t]]))
    return np.concatenate(out_c), np.concatenate(out_a), np.concatenate(out_o)


# --------------------------------------------------------------------------- rasteriser

# Coverage is decided on vertices snapped to 1/256 px, llvmpipe's subpixel precision, after clipping to the
# view volume (render() clips x and y too: llvmpipe snaps the clipped vertex, so a pixel 0.001 px from an edge
# that leaves the viewport otherwise goes to the other face). Measured: coverage identical in all 66 scenes.
SUBPIXEL_BITS = 8


def rasterize(clip: np.ndarray, width: int, height: int, order: np.ndarray | None = None,
              subpixel_bits: int | None = SUBPIXEL_BITS):
    """Depth-tested coverage of triangles given in clip space (already near-clipped).

    Coverage (the edge functions and the tie rule) uses window coordinates snapped to
    2^-subpixel_bits of a pixel (SUBPIXEL_BITS), as fixed-point rasterisers do (None: the exact
    float64 positions); the barycentrics that interpolate the attributes use the exact positions.

    Parameters
    ----------
    clip : (t, 3, 4) float64 clip-space vertices, w > 0.
    width, height : viewport size in pixels.
    order : (t,) draw order used to break depth ties (first drawn wins, ``GL_LESS``).

    Returns
    -------
    winner : (height, width) int, index into ``clip`` of the visible triangle, -1 if none,
        rows bottom to top (GL window coordinates).
    bary : (height, width, 3) float64 screen-space barycentrics of the pixel centre.
    depth : (height, width) float64 window depth, 1 where uncovered.
    """
    t_count = clip.shape[0]
    order = np.arange(t_count) if order is None else order
    w = clip[..., 3]
    ndc = clip[..., :3] / w[..., None]
    sx = (ndc[..., 0] + 1.0) * 0.5 * width  # viewport transform, §13.8.1
    sy = (ndc[..., 1] + 1.0) * 0.5 * height
    sz = (ndc[..., 2] + 1.0) * 0.5

    # orient every triangle counter-clockwise (no face culling: both windings are drawn)
    area2 = (sx[:, 1] - sx[:, 0]) * (sy[:, 2] - sy[:, 0]) - (sx[:, 2] - sx[:, 0]) * (sy[:, 1] - sy[:, 0])
    flip = area2 < 0
    perm = np.where(flip[:, None], [0, 2, 1], [0, 1, 2])
    rows = np.arange(t_count)[:, None]
    sx, sy, sz = sx[rows, perm], sy[rows, perm], sz[rows, perm]
    area2 = np.abs(area2)
    if subpixel_bits is None:
        qx, qy = sx, sy
    else:  # multiples of 2^-8 below 2^13: the edge functions below are exact in float64
        step = float(2 ** subpixel_bits)
        qx, qy = np.round(sx * step) / step, np.round(sy * step) / step
    qarea2 = (qx[:, 1] - qx[:, 0]) * (qy[:, 2] - qy[:, 0]) - (qx[:, 2] - qx[:, 0]) * (qy[:, 1] - qy[:, 0])

    # pixels whose centre lies in the bounding box
    with np.errstate(invalid="ignore"):
        x0 = np.clip(np.ceil(qx.min(axis=1) - 0.5), 0, width).astype(np.int64)
        x1 = np.clip(np.floor(qx.max(axis=1) - 0.5), -1, width - 1).astype(np.int64)
        y0 = np.clip(np.ceil(qy.min(axis=1) - 0.5), 0, height).astype(np.int64)
        y1 = np.clip(np.floor(qy.max(axis=1) - 0.5), -1, height - 1).astype(np.int64)
    nx, ny = np.maximum(x1 - x0 + 1, 0), np.maximum(y1 - y0 + 1, 0)
    # a triangle that snapping collapses (or turns over) covers nothing, as in fixed-point rasterisers
    valid = (area2 > 0) & (qarea2 > 0) & (nx > 0) & (ny > 0) & np.isfinite(area2)
    counts = np.where(valid, nx * ny, 0)

    # tie rule per edge i (from vertex i+1 to i+2, the edge opposite vertex i): a centre exactly on an edge
    # belongs to the triangle whose left or bottom edge it is (GL window coordinates, y up). llvmpipe applies
    # the top-left rule in its own y-down coordinates, which into an FBO is bottom-left here (measured:
    # triangle pairs sharing a vertical, a horizontal and two diagonal edges through pixel centres)
    ea, eb = [1, 2, 0], [2, 0, 1]
    dx = qx[:, eb] - qx[:, ea]
    dy = qy[:, eb] - qy[:, ea]
    owns_ties = (dy < 0) | ((dy == 0) & (dx > 0))

    n_pix = width * height
    best_key = np.full(n_pix, np.iinfo(np.int64).max)
    best_tri = np.full(n_pix, -1, np.int64)
    best_bary = np.zeros((n_pix, 3))
    best_z = np.ones(n_pix)
    depth_scale = float(2 ** DEPTH_BITS - 1)

    cum = np.cumsum(counts)
    start = 0
    while start < t_count:
        base = cum[start - 1] if start else 0
        stop = int(np.searchsorted(cum, base + MAX_CANDIDATES, side="right"))
        stop = max(stop, start + 1)
        tris = np.arange(start, stop)
        n = counts[tris]
        total = int(n.sum())
        start = stop
        if total == 0:
            continue
        t = np.repeat(tris, n)
        offsets = np.repeat(np.cumsum(n) - n, n)
        local = np.arange(total) - offsets
        px = x0[t] + local % nx[t]
        py = y0[t] + local // nx[t]
        cx, cy = px + 0.5, py + 0.5
        e = np.empty((total, 3))
        q = np.empty((total, 3))
        for i in range(3):  # edge function of the edge opposite vertex i: exact (barycentrics), snapped (coverage)
            a, b = ea[i], eb[i]
            e[:, i] = (sx[t, b] - sx[t, a]) * (cy - sy[t, a]) - (sy[t, b] - sy[t, a]) * (cx - sx[t, a])
            q[:, i] = (qx[t, b] - qx[t, a]) * (cy - qy[t, a]) - (qy[t, b] - qy[t, a]) * (cx - qx[t, a])
        inside = ((q > 0) | ((q == 0) & owns_ties[t])).all(axis=1)
        t, px, py, e = t[inside], px[inside], py[inside], e[inside]
        bary = e / area2[t, None]
        z = (bary * sz[t]).sum(axis=1)
        keep = (z >= 0.0) & (z <= 1.0)  # far (and near, for rounding) clipping per fragment
        t, px, py, bary, z = t[keep], px[keep], py[keep], bary[keep], z[keep]
        pix = py * width + px
        zq = np.round(z * depth_scale).astype(np.int64)
        # key: quantised depth, then draw order; smaller wins (GL_LESS, earlier draw first)
        key = zq * (t_count + 1) + order[t]
        srt = np.lexsort((key, pix))
        pix_s = pix[srt]
        first = np.ones(len(srt), bool)
        first[1:] = pix_s[1:] != pix_s[:-1]
        sel = srt[first]
        p = pix[sel]
        # a later chunk wins only on strictly smaller depth (equal depth: the earlier draw stays)
        better = zq[sel] * (t_count + 1) < (best_key[p] // (t_count + 1)) * (t_count + 1)
        better |= best_tri[p] < 0
        p, sel = p[better], sel[better]
        best_key[p] = key[sel]
        best_tri[p] = t[sel]
        best_bary[p] = bary[sel]
        best_z[p] = z[sel]

    bary_full = np.zeros((n_pix, 3))
    ok = best_tri >= 0
    # undo the orientation swap so barycentrics refer to the caller's vertex order
    tri_perm = perm[best_tri[ok]]
    bary_full[np.nonzero(ok)[0][:, None], tri_perm] = best_bary[ok]
    return (best_tri.reshape(height, width), bary_full.reshape(height, width, 3), best_z.reshape(height, width))



# --------------------------------------------------------------------------- the fragments a model lights

@dataclass
class Fragments:
    """The interpolated inputs of every covered pixel, as the reference solutions compute them."""

    epos: np.ndarray  # (n, 3) eye-space position
    enorm: np.ndarray  # (n, 3) eye-space normal (inverse transpose of the model-view), not unit length
    uv: np.ndarray | None = None  # (n, 2) texture coordinates
    etangent: np.ndarray | None = None  # (n, 4): mat3(model-view) · tangent.xyz, and its w
    # (n, 2) ∂uv/∂x and ∂uv/∂y (window coordinates: x right, y up): as GPUs take them for the level
    # of detail, across the pixel's 2×2 quad (render(sampling="gpu"), the default), or the exact
    # derivative at the pixel centre (sampling="spec")
    duv_dx: np.ndarray | None = None
    duv_dy: np.ndarray | None = None
    exact: bool = False  # sampling="spec": textures sampled by the specification's formulas read literally

    def sample(self, texture, uv: np.ndarray | None = None) -> np.ndarray:
        """``texture(sampler2D, uv)`` (n, 4) with these fragments' derivatives (uv defaults to theirs;
        derivatives only apply to the fragments' own uv: another lookup is taken at level 0)."""
        if uv is None:
            assert self.uv is not None  # a textured model's fragments carry their uv
            return sample_2d(texture, self.uv, self.duv_dx, self.duv_dy, exact=self.exact)
        return sample_2d(texture, uv, exact=self.exact)


@dataclass
class Raster:
    """One scene drawn without lighting: rows bottom to top (GL window coordinates)."""

    covered: np.ndarray  # (h, w) bool
    depth: np.ndarray  # (h, w) float64 window depth in [0, 1]; 1 where uncovered
    triangle: np.ndarray  # (n,) int: the mesh triangle seen at each covered pixel (row-major order)
    fragments: Fragments  # the covered pixels' inputs, in the same order


def pipeline(scene: Scene, mesh, projection_matrix=None, sampling: str = "gpu") -> Raster:
    """Run the pipeline for ``scene``'s ``mesh`` (``projection_matrix`` overriding the camera's) and
    interpolate every output a lighting model reads, with the texture coordinates' derivatives as
    ``sampling`` takes them: "gpu" across the pixel's 2×2 quad, "spec" at the pixel centre."""
    matrices = {"model_matrix": scene.model_matrix, "view_matrix": scene.view_matrix,
                "projection_matrix": scene.projection_matrix if projection_matrix is None else projection_matrix}
    width, height = scene.resolution
    clip, eye, enorm = vertex_stage(matrices, mesh.positions, mesh.normals)
    parts = [eye, enorm]
    if mesh.texcoords is not None:
        parts.append(np.asarray(mesh.texcoords, np.float64))
    if mesh.tangents is not None:
        mv = matrices["view_matrix"] @ matrices["model_matrix"]
        t = np.asarray(mesh.tangents, np.float64)
        parts.append(np.c_[t[:, :3] @ mv[:3, :3].T, t[:, 3]])
    idx = mesh.indices.astype(np.int64)
    attrs = np.concatenate(parts, axis=1)[idx]  # (t, 3, k)
    tri_clip, tri_attrs, order = clip_near(clip[idx], attrs, np.arange(len(idx)), planes=_VIEW_VOLUME)
    winner, bary, depth = rasterize(tri_clip, width, height, order)

    covered = winner >= 0
    t = winner[covered]
    b = bary[covered]
    inv_w = 1.0 / tri_clip[t, :, 3]

    def interpolate(weights):
        pc = weights * inv_w
        pc = pc / pc.sum(axis=1, keepdims=True)  # perspective-correct weights, eq. 14.9
        return (pc[..., None] * tri_attrs[t]).sum(axis=1)

    a = interpolate(b)
    frags = Fragments(a[:, :3], a[:, 3:6], exact=sampling == "spec")
    k = 6
    if mesh.texcoords is not None:
        frags.uv = a[:, k:k + 2]
        # ∂b/∂x, ∂b/∂y of the screen-space barycentrics (affine per triangle): the uv one pixel over
        w_ = tri_clip[t, :, 3]
        sx = (tri_clip[t, :, 0] / w_ + 1.0) * 0.5 * width
        sy = (tri_clip[t, :, 1] / w_ + 1.0) * 0.5 * height
        area2 = (sx[:, 1] - sx[:, 0]) * (sy[:, 2] - sy[:, 0]) - (sx[:, 2] - sx[:, 0]) * (sy[:, 1] - sy[:, 0])
        dbx = np.stack([sy[:, 1] - sy[:, 2], sy[:, 2] - sy[:, 0], sy[:, 0] - sy[:, 1]], axis=1) / area2[:, None]
        dby = np.stack([sx[:, 2] - sx[:, 1], sx[:, 0] - sx[:, 2], sx[:, 1] - sx[:, 0]], axis=1) / area2[:, None]
        if sampling == "spec":  # the derivative at the pixel centre (eq. 8.7 read literally)
            uvs = tri_attrs[t][..., k:k + 2]
            frags.duv_dx, frags.duv_dy = (_perspective_derivative(b, d, inv_w, uvs) for d in (dbx, dby))
        else:  # across the 2×2 quad, its origin at even x and y in window coordinates (llvmpipe, measured)
            py, px = np.nonzero(covered)
            origin = b + dbx * ((px & ~1) - px)[:, None] + dby * ((py & ~1) - py)[:, None]
            uv0 = interpolate(origin)[:, k:k + 2]
            frags.duv_dx = interpolate(origin + dbx)[:, k:k + 2] - uv0
            frags.duv_dy = interpolate(origin + dby)[:, k:k + 2] - uv0
        k += 2
    if mesh.tangents is not None:
        frags.etangent = a[:, k:k + 4]
    return Raster(covered, depth, order[t], frags)


def _perspective_derivative(b: np.ndarray, db: np.ndarray, inv_w: np.ndarray, values: np.ndarray) -> np.ndarray:
    """d/dx of the perspective-correct interpolation Σ bᵢ aᵢ/wᵢ / Σ bᵢ/wᵢ along a screen direction in
    which the barycentrics change by ``db`` per pixel: (N'·D − N·D') / D²."""
    num = ((b * inv_w)[..., None] * values).sum(axis=1)
    den = (b * inv_w).sum(axis=1, keepdims=True)
    dnum = ((db * inv_w)[..., None] * values).sum(axis=1)
    dden = (db * inv_w).sum(axis=1, keepdims=True)
    return (dnum * den - num * dden) / (den * den)
