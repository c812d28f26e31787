"""An independent float64 reference: the scenes rasterised and lit in NumPy, no GLSL, no GL.

The GL reference images are renders of the reference solutions by one driver. If that
solution or that driver is wrong, every student is graded against a wrong picture. This
module renders the same scenes from the same data (:meth:`grader.scene.Scene.uniforms`
and the mesh) by a different route — the fixed-function pipeline written out in float64
and the lecture's four lighting models evaluated per pixel — so CI can check that the two
agree (tests/test_oracle.py; figures in docs/accuracy.md, "Reference oracle"). dEQP builds
the references of its shader-render tests the same way (a software evaluation of the
expected shader result at each fragment).

Pipeline, following the OpenGL 4.5 core specification:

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

Textures are sampled by GL's rules with llvmpipe's implementation choices where the specification
leaves them open (:mod:`grader.sampling`), at the per-quad derivatives GPUs take.

Triangles are rasterised all at once: every triangle's bounding-box pixels are expanded
into one array of candidate fragments (in chunks), tested with edge functions and
resolved by a sort on (pixel, depth, draw order). The 28 scenes render in a few seconds.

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
from scipy import ndimage

from .scene import Material, Scene

DEPTH_BITS = 24  # moderngl's depth_renderbuffer is GL_DEPTH_COMPONENT24
MAX_CANDIDATES = 1_000_000  # candidate fragments per chunk: ~150 MB peak at ~150 B each
_EIGHT = np.ones((3, 3), bool)


@dataclass
class OracleFrame:
    """The oracle's render of one scene (rows top to bottom, like :class:`grader.gl.Frame`)."""

    color: np.ndarray  # (h, w, 3) float64, unclamped
    coverage: np.ndarray  # (h, w) bool
    depth: np.ndarray  # (h, w) float64 window depth in [0, 1]; 1 where uncovered
    triangle: np.ndarray  # (h, w) int: index of the mesh triangle seen there, -1 where uncovered
    edges: np.ndarray  # (h, w) bool: next to a jump a sub-pixel shift can move (see discontinuities)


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


# --------------------------------------------------------------------------- lighting

def _normalize(v: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def _shininess(material: Material) -> float:
    """The material's specular exponent: the models with a highlight read it, and the assignment's
    lighting model makes it a required material field, so a loaded scene has it."""
    assert material.shininess is not None
    return float(material.shininess)


def _lights(scene: Scene):
    return [tuple(np.asarray(v, np.float64) for v in (li.position, li.Ia, li.Id, li.Is)) for li in scene.lights]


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


def shade(scene: Scene, epos: np.ndarray, enorm: np.ndarray, pow_error: int = 0):
    """The lecture's models per fragment, in eye space (the handouts' formulas, grader.lighting),
    from the scene's own lights and material: independent of the names the interface gives them.

    Returns (colour (n, 3), label (n,) int): ``label`` numbers the pieces of the
    piecewise-constant factors (cel bands and the highlight step; 0 for the smooth
    models) so that jumps between them can be found.

    Blinn-Phong: ``Ka·Ia + max(Kd·(l·n)·Id, 0) + Ks·Is·max(n·h, 0)^s``, h = norm(l + v);
    Phong: the specular term ``max(r·v, 0)^s`` with r = reflect(-l, n) = 2(n·l)n - l;
    cel: ``Ka·Ia + Kd·Id·floor(max(l·n, 0)·L)/L + Ks·Is·step(0.5, max(n·h, 0)^s)``;
    multi_light: the Blinn-Phong sum over i < num_lights, each with its own Ka·Ia[i].
    The light position is given in world space and moved to eye space by the view matrix.
    """
    lighting_model = scene.lighting_model
    view = scene.view_matrix
    m = scene.material
    ka, kd, ks = (np.asarray(x, np.float64)[:3] for x in (m.Ka, m.Kd, m.Ks))
    s = _shininess(m)
    n = _normalize(enorm)
    v = _normalize(-epos)
    color = np.zeros(epos.shape)
    label = np.zeros(epos.shape[0], np.int64)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for pos, ia, id_, is_ in _lights(scene):
            lpos = view @ pos
            l = np.broadcast_to(_normalize(lpos[:3]), epos.shape) if pos[3] == 0.0 else _normalize(lpos[:3] - epos)
            ln = _dot(l, n)
            if lighting_model == "phong":
                r = 2.0 * ln[:, None] * n - l
                lobe = spec_pow(np.maximum(_dot(r, v), 0.0), s, pow_error)
            else:
                h = _normalize(l + v)
                lobe = spec_pow(np.maximum(_dot(n, h), 0.0), s, pow_error)
            ambient = ka * ia[:3]
            if lighting_model == "cel":
                levels = int(dict(scene.values)["cel_levels"])
                band = np.floor(np.maximum(ln, 0.0) * levels)
                highlight = (lobe >= 0.5).astype(np.float64)  # step(0.5, x) = x < 0.5 ? 0 : 1
                color += ambient + (kd * id_[:3]) * (band / levels)[:, None] + (ks * is_[:3]) * highlight[:, None]
                label = np.nan_to_num(band, nan=-1).astype(np.int64) * 2 + highlight.astype(np.int64)
            else:
                diffuse = np.maximum((kd * id_[:3]) * ln[:, None], 0.0)  # max() per channel, as the solution
                color += ambient + diffuse + (ks * is_[:3]) * lobe[:, None]
    return color, label


# --------------------------------------------------------------------------- edges

def _weld(mesh, texcoords: bool = False) -> np.ndarray:
    """(t, 3) vertex ids where vertices with the same position and normal (and, for a textured scene,
    texture coordinates: a UV seam is a jump in the texture) are one."""
    key = np.c_[np.round(np.asarray(mesh.positions, np.float64), 5), np.round(np.asarray(mesh.normals, np.float64), 4)]
    if texcoords and mesh.texcoords is not None:
        key = np.c_[key, np.round(np.asarray(mesh.texcoords, np.float64), 5)]
    _, inverse = np.unique(key, axis=0, return_inverse=True)
    return inverse.reshape(-1)[mesh.indices.astype(np.int64)]


def discontinuities(triangle: np.ndarray, label: np.ndarray, welded: np.ndarray) -> np.ndarray:
    """Covered pixels next to a jump that a sub-pixel change of the raster can move.

    A pixel is marked when one of its 8 neighbours is uncovered, shows a triangle that
    shares no (welded) vertex with its own (an occlusion contour or a crease), or has a
    different ``label`` (a cel band or highlight boundary). Both sides are marked.
    """
    h, w = triangle.shape
    covered = triangle >= 0
    verts = np.where(covered[..., None], welded[np.maximum(triangle, 0)], -1)
    marked = np.zeros((h, w), bool)
    pad_t = np.pad(triangle, 1, constant_values=-1)
    pad_v = np.pad(verts, ((1, 1), (1, 1), (0, 0)), constant_values=-2)
    pad_l = np.pad(label, 1, constant_values=-1)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dy == 0 and dx == 0:
                continue
            nt = pad_t[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
            nv = pad_v[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
            nl = pad_l[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
            shares = (verts[..., :, None] == nv[..., None, :]).any(axis=(2, 3))
            jump = (nt < 0) | ((nt != triangle) & ~shares) | (nl != label)
            marked |= jump
    return marked & covered


# --------------------------------------------------------------------------- textures

# GL's texture sampling, with llvmpipe's implementation choices where the specification leaves them
# open (grader/sampling.py; figures in docs/accuracy.md, "Texture sampling")
from .sampling import sample_2d, sample_cube, texel_label, undecided as sampling_undecided  # noqa: E402


# --------------------------------------------------------------------------- the entry points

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


def _lecture(scene: Scene, f: Fragments, pow_error: int):
    return shade(scene, f.epos, f.enorm, pow_error)


# lighting model name (grader.lighting) -> fn(scene, Fragments, pow_error) -> (colour (n, 3), label (n,))
SHADERS = {name: _lecture for name in ("blinn_phong", "phong", "cel", "multi_light")}
SHADED = tuple(SHADERS)


def render(scene: Scene, mesh=None, projection_matrix=None, pow_error: int = 0, sampling: str = "gpu") -> OracleFrame:
    """Render one scene in float64: colour (h, w, 3) and coverage (h, w), rows top to bottom.

    ``projection_matrix`` overrides the camera's (e.g. a jittered one); ``mesh`` defaults
    to the scene's mesh; ``pow_error`` ±1 evaluates pow() at the edge of the precision
    GLSL allows (:func:`spec_pow`); ``sampling`` "gpu" samples textures with the implementation
    choices GPUs make (per-quad derivatives, 8-bit weights: grader/sampling.py), "spec" by the
    specification's formulas read literally (per-pixel derivatives, real weights).
    """
    if sampling not in ("gpu", "spec"):
        raise ValueError(f"sampling is 'gpu' or 'spec', not {sampling!r}")
    if scene.lighting_model not in SHADERS:
        raise ValueError(f"the oracle has no formula for lighting model {scene.lighting_model!r}")
    if mesh is None:
        from .draw import mesh_for

        mesh = mesh_for(scene)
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
    rgb, lab = SHADERS[scene.lighting_model](scene, frags, pow_error)

    color = np.empty((height, width, 3))
    color[:] = np.asarray(scene.background, np.float64)
    color[covered] = rgb
    label = np.full((height, width), -1, np.int64)
    label[covered] = lab
    triangle = np.full((height, width), -1, np.int64)
    triangle[covered] = order[t]
    # GL window rows run bottom to top; images here run top to bottom
    color, covered, depth, triangle, label = (x[::-1].copy() for x in (color, covered, depth, triangle, label))
    edges = discontinuities(triangle, label, _weld(mesh, texcoords=bool(scene.textures)))
    return OracleFrame(color, covered, depth, triangle, edges)


def _perspective_derivative(b: np.ndarray, db: np.ndarray, inv_w: np.ndarray, values: np.ndarray) -> np.ndarray:
    """d/dx of the perspective-correct interpolation Σ bᵢ aᵢ/wᵢ / Σ bᵢ/wᵢ along a screen direction in
    which the barycentrics change by ``db`` per pixel: (N'·D − N·D') / D²."""
    num = ((b * inv_w)[..., None] * values).sum(axis=1)
    den = (b * inv_w).sum(axis=1, keepdims=True)
    dnum = ((db * inv_w)[..., None] * values).sum(axis=1)
    dden = (db * inv_w).sum(axis=1, keepdims=True)
    return (dnum * den - num * dden) / (den * den)


@dataclass(frozen=True)
class Agreement:
    """How a GL image agrees with the oracle's render of the same scene (units: 1/255)."""

    interior_pixels: int
    interior_max_diff: float  # worst channel difference over covered interior pixels
    interior_over: int  # interior pixels beyond the interior tolerance
    edge_pixels: int
    edge_failing: int  # edge pixels the shift-tolerant gate rejects
    coverage_mismatch: int  # pixels covered in one image only

    def passed(self, max_edge_failing_fraction: float = 0.0) -> bool:
        return self.interior_over == 0 and self.edge_failing <= max_edge_failing_fraction * max(self.edge_pixels, 1)


INTERIOR_TOLERANCE = 2.0  # /255: the reference is 8-bit, the oracle exact; rounding alone is 0.5
EDGE_TOLERANCE = 2.0  # /255, with a 1-pixel shift radius


def agreement(image: np.ndarray, coverage: np.ndarray, frame: OracleFrame,
              interior_tolerance: float = INTERIOR_TOLERANCE, edge_tolerance: float = EDGE_TOLERANCE,
              shift_radius: int = 1) -> Agreement:
    """Compare an 8-bit GL image (float in [0, 1]) and its coverage with the oracle's frame.

    Interior pixels (covered in both, coverage eroded by one pixel in both, and not next
    to a jump the oracle found) must be within ``interior_tolerance``; all other pixels
    of the object region are judged by :func:`grader.compare.failing_pixels` with
    ``shift_radius`` (a pixel passes if it lies within the other image's neighbourhood
    range, widened by ``edge_tolerance``), both ways. A pixel only one image covers, next to one
    both cover (a tie on a silhouette: the fill rule is the driver's), is counted in
    ``coverage_mismatch``, not judged by its colour: on a textured surface it may show a texel, or
    a face behind, that no neighbour in the other image shows. Farther from the shared coverage
    (a raster shifted by a whole pixel) it is judged as any other.
    """
    from .compare import failing_pixels, object_region

    oracle = np.clip(np.nan_to_num(frame.color, nan=0.0), 0.0, 1.0)
    interior = (ndimage.binary_erosion(coverage, _EIGHT) & ndimage.binary_erosion(frame.coverage, _EIGHT)
                & ~frame.edges)
    diff = np.abs(np.asarray(image, np.float64) - oracle).max(axis=2) * 255.0
    region = object_region(coverage, frame.coverage)
    edge = region & ~interior
    fail = failing_pixels(np.asarray(image, np.float64), oracle, shift_radius=shift_radius,
                          tolerance=edge_tolerance / 255.0 + 1e-9) & edge
    tie = (coverage != frame.coverage) & ndimage.binary_dilation(coverage & frame.coverage, _EIGHT)
    fail &= ~tie
    return Agreement(
        interior_pixels=int(interior.sum()),
        interior_max_diff=float(diff[interior].max()) if interior.any() else 0.0,
        interior_over=int((diff[interior] > interior_tolerance + 1e-6).sum()),
        edge_pixels=int(edge.sum()),
        edge_failing=int(fail.sum()),
        coverage_mismatch=int((coverage != frame.coverage).sum()),
    )


# --------------------------------------------------------------------------- textured models (issue 12)
# texture_mapping and toon_ramp (grader.lighting): the lecture's Blinn-Phong and cel shading with
# their colours read from the scene's textures by name ("diffuse", "specular"; "ramp").

def _scene_texture(scene: Scene, name: str):
    textures = dict(scene.textures)
    if name not in textures:
        raise ValueError(f"{scene.assignment}/{scene.name}: lighting model {scene.lighting_model!r} reads the "
                         f"texture named {name!r}; the scene's 'textures:' has {sorted(textures) or 'none'}")
    return textures[name]


def _light_vectors(scene: Scene, f: Fragments):
    """Per light: (l, n, v, h, Ia, Id, Is) in eye space, as the lecture's shaders compute them."""
    n = _normalize(f.enorm)
    v = _normalize(-f.epos)
    for pos, ia, id_, is_ in _lights(scene):
        lpos = scene.view_matrix @ pos
        l = np.broadcast_to(_normalize(lpos[:3]), f.epos.shape) if pos[3] == 0.0 else _normalize(lpos[:3] - f.epos)
        yield l, n, v, _normalize(l + v), ia[:3], id_[:3], is_[:3]


def _nearest_label(texture, uv: np.ndarray) -> np.ndarray:
    """The texel value a nearest-filtered texture reads (its jumps are edges); 0 for a filtered one."""
    return texel_label(texture, uv) if texture.filter == "nearest" else np.zeros(len(uv), np.int64)


def _texture_mapping(scene: Scene, f: Fragments, pow_error: int):
    """Ka·Ia·D + max(Kd·D·(l·n)·Id, 0) + Ks·S·Is·max(n·h, 0)^s with D, S the diffuse and specular maps."""
    if f.uv is None:
        raise ValueError(f"{scene.assignment}/{scene.name}: texture_mapping needs a mesh with texture coordinates")
    m = scene.material
    ka, kd, ks = (np.asarray(x, np.float64)[:3] for x in (m.Ka, m.Kd, m.Ks))
    diffuse_map, specular_map = _scene_texture(scene, "diffuse"), _scene_texture(scene, "specular")
    d = f.sample(diffuse_map)[:, :3]
    s = f.sample(specular_map)[:, :3]
    color = np.zeros(f.epos.shape)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for l, n, v, h, ia, id_, is_ in _light_vectors(scene, f):
            lobe = spec_pow(np.maximum(_dot(n, h), 0.0), _shininess(m), pow_error)
            color += ka * ia * d + np.maximum(kd * d * id_ * _dot(l, n)[:, None], 0.0) + ks * s * is_ * lobe[:, None]
    label = _nearest_label(diffuse_map, f.uv) * (1 << 31) + _nearest_label(specular_map, f.uv)
    return color, label


def _toon_ramp(scene: Scene, f: Fragments, pow_error: int):
    """Ka·Ia + Kd·Id·ramp(max(l·n, 0), 0.5) + Ks·Is·step(0.5, max(n·h, 0)^s); the label numbers the
    ramp texel read and the highlight step, whose boundaries are edges."""
    m = scene.material
    ka, kd, ks = (np.asarray(x, np.float64)[:3] for x in (m.Ka, m.Kd, m.Ks))
    ramp = _scene_texture(scene, "ramp")
    color = np.zeros(f.epos.shape)
    label = np.zeros(len(f.epos), np.int64)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for l, n, v, h, ia, id_, is_ in _light_vectors(scene, f):
            u = np.nan_to_num(np.maximum(_dot(l, n), 0.0))
            uv = np.stack([u, np.full(len(u), 0.5)], axis=1)
            band = f.sample(ramp, uv)[:, :3]  # no derivatives: the ramp has no mipmaps
            lobe = spec_pow(np.maximum(_dot(n, h), 0.0), _shininess(m), pow_error)
            highlight = (lobe >= 0.5).astype(np.float64)  # step(0.5, x) = x < 0.5 ? 0 : 1
            color += ka * ia + kd * id_ * band + ks * is_ * highlight[:, None]
            # the ramp colour read and the step, per light (int64 arithmetic wraps: a collision needs 2^63 luck)
            label = label * 1_000_003 + texel_label(ramp, uv) * 2 + highlight.astype(np.int64)
    return color, label


SHADERS.update(texture_mapping=_texture_mapping, toon_ramp=_toon_ramp)
SHADED = tuple(SHADERS)


# --------------------------------------------------------------------------- attenuation and spotlights (issue 12)

def attenuated_spotlights(scene: Scene, f: Fragments, pow_error: int = 0):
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
    ka, kd, ks = (np.asarray(x, np.float64)[:3] for x in (m.Ka, m.Kd, m.Ks))
    shininess = _shininess(m)
    epos = f.epos
    n = _normalize(f.enorm)
    v = _normalize(-epos)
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
            h = _normalize(l + v)
            lobe = spec_pow(np.maximum(_dot(n, h), 0.0), shininess, pow_error)
            diffuse = np.maximum((kd * id_) * _dot(l, n)[:, None], 0.0)  # max() per channel, as the solution
            color += ka * ia + (att * spot)[:, None] * (diffuse + (ks * is_) * lobe[:, None])
    return color, label


SHADERS["attenuation"] = attenuated_spotlights
SHADED = tuple(SHADERS)  # again: the models registered since the first count (robustness reads it)


# --------------------------------------------------------------------------- issue 12: normal and environment maps

def _only_texture(scene: Scene, kind: str):
    """The one texture of ``kind`` ("2d" | "cube") the scene binds to a sampler (the model's map, whatever its name)."""
    found = [t for _, _, t in scene.texture_bindings() if t.kind == kind]
    if len(found) != 1:
        raise ValueError(f"{scene.assignment}/{scene.name}: lighting model {scene.lighting_model!r} reads exactly one "
                         f"{'cube map' if kind == 'cube' else '2D texture'}; the scene binds {len(found)}")
    return found[0]


def perturbed_normal(scene: Scene, f: Fragments):
    """The normal-mapped eye-space normal (n, 3) and its undecided fragments (n,): the map's texel remapped
    to [-1, 1] and carried from tangent space by the fragment's TBN basis (N normalised, T made
    perpendicular to N and normalised, B = w·N×T)."""
    if f.uv is None or f.etangent is None:
        raise ValueError(f"{scene.assignment}/{scene.name}: normal mapping needs a mesh with texture coordinates")
    with np.errstate(invalid="ignore", divide="ignore"):
        N = _normalize(f.enorm)
        t = f.etangent[:, :3]
        T = _normalize(t - N * _dot(N, t)[:, None])
        B = f.etangent[:, 3:4] * np.cross(N, T)
        texture = _only_texture(scene, "2d")
        m = sample_2d(texture, f.uv)[:, :3] * 2.0 - 1.0  # level 0: every scene magnifies its normal map
        undecided = sampling_undecided(texture, f.uv)
        return _normalize(T * m[:, 0:1] + B * m[:, 1:2] + N * m[:, 2:3]), undecided


def _bump_mapping(scene: Scene, f: Fragments, pow_error: int):
    n, undecided = perturbed_normal(scene, f)
    rgb, _ = shade(scene, f.epos, n, pow_error)
    return rgb, undecided.astype(np.int64)  # undecided texels as a label: the edge map keeps them out of the interior


SHADERS["bump_mapping"] = _bump_mapping


def reflection_world(scene: Scene, epos: np.ndarray, n: np.ndarray) -> np.ndarray:
    """r = reflect(-v, n) = 2(n·v)n − v, computed in eye space and turned to world space by the view's rotation
    (a look-at view is a rotation and a translation: world = Rᵀ·eye for directions)."""
    v = _normalize(-epos)
    r = 2.0 * _dot(n, v)[:, None] * n - v
    return r @ np.asarray(scene.view_matrix, np.float64)[:3, :3]  # rows: (Rᵀ r)ᵀ = rᵀ R


def _environment_map(scene: Scene, f: Fragments, pow_error: int):
    with np.errstate(invalid="ignore", divide="ignore"):
        n = _normalize(f.enorm)
        phong, _ = shade(scene, f.epos, n, pow_error)
        env = sample_cube(_only_texture(scene, "cube"), reflection_world(scene, f.epos, n))
    rho = float(np.ravel(dict(scene.material.extra)["reflectivity"])[0])
    return (1.0 - rho) * phong + rho * env[:, :3], np.zeros(len(phong), np.int64)


SHADERS["environment_map"] = _environment_map
SHADED = tuple(SHADERS)


# --------------------------------------------------------------------------- issue 12: the moving light
# Blinn-Phong per frame: each frame of an animated scene is a Scene of its own with that frame's
# light position, so the lecture's shading applies unchanged.
SHADERS["moving_light"] = _lecture
SHADED = tuple(SHADERS)
