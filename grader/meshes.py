"""Meshes the scenes draw: procedural shapes and a Wavefront OBJ loader.

Every mesh is a :class:`Mesh` of float32 positions and unit normals, texture coordinates
(every built-in shape has them; an OBJ file where it gives ``vt``) and tangents where there
are texture coordinates, RGBA vertex colours where an OBJ file gives ``v x y z r g b`` or the
scene's ``vertex_colors:`` makes them (:func:`with_vertex_colors`), with uint32 triangle
indices. Nothing here touches OpenGL, so the NumPy oracle rasteriser and the GL renderer read
exactly the same geometry.

Tangents (xyz along increasing u, w = ±1 the sign of the bitangent along increasing v,
B = w·cross(N, T)) are analytic for the built-in shapes and, for OBJ models, accumulated
per vertex from each triangle's UV mapping (Lengyel 2001) and made orthogonal to the
vertex normal, the convention MikkTSpace follows. MikkTSpace itself would have been the
library to use: its Python binding pymikktspace (last release 0.3.0, 2021) no longer
builds (its Cython source is rejected by Cython 3), and trimesh computes no tangents.

The OBJ loader is our own (about 80 lines) rather than trimesh or pywavefront: we need
only ``v``/``vt``/``vn``/``f`` with polygon fans and negative indices, we must keep the
file's vertex normals exactly (trimesh merges and may re-derive them), pywavefront has
had no release since 2020, and a parser of our own gives file:line errors for a bad
model instead of a library's traceback.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


class MeshError(ValueError):
    """A mesh declaration or file that cannot be turned into triangles."""


@dataclass(frozen=True)
class Mesh:
    positions: np.ndarray  # (n, 3) float32
    normals: np.ndarray  # (n, 3) float32, unit length
    indices: np.ndarray  # (m, 3) uint32
    texcoords: np.ndarray | None = None  # (n, 2) float32
    name: str = ""
    tangents: np.ndarray | None = None  # (n, 4) float32: unit tangent along +u, w = bitangent sign
    colors: np.ndarray | None = None  # (n, 4) float32 RGBA in [0, 1]: the color stream

    @property
    def triangle_count(self) -> int:
        return int(self.indices.shape[0])


def _finish(name, positions, normals, indices, texcoords=None, tangents=None, bitangents=None, colors=None) -> Mesh:
    """The mesh as float32/uint32 arrays. ``tangents``/``bitangents`` (n, 3): analytic ∂P/∂u and ∂P/∂v
    directions; without them, where there are texcoords, they are accumulated from the triangles.
    ``colors``: (n, 4) RGBA."""
    positions = np.asarray(positions, dtype=np.float64)
    normals = _unit(np.asarray(normals, dtype=np.float64))
    indices = np.ascontiguousarray(indices, dtype=np.uint32).reshape(-1, 3)
    tangent4 = None
    if texcoords is not None:
        texcoords = np.ascontiguousarray(texcoords, dtype=np.float32)
        if tangents is None:
            tangents, bitangents = _triangle_tangents(positions, np.asarray(texcoords, np.float64), indices)
        tangent4 = _orthogonal_tangents(normals, np.asarray(tangents, np.float64), np.asarray(bitangents, np.float64))
    if colors is not None:
        colors = np.ascontiguousarray(colors, dtype=np.float32)
    return Mesh(np.ascontiguousarray(positions, dtype=np.float32), np.ascontiguousarray(normals, dtype=np.float32),
                indices, texcoords, name, tangent4, colors)


VERTEX_COLORS = ("by_normal", "by_position")  # a mesh's ``vertex_colors:``, besides a constant [r, g, b, a]


def with_vertex_colors(mesh: Mesh, spec) -> Mesh:
    """``mesh`` with the color stream that ``vertex_colors:`` declares (it replaces an OBJ file's own):

    - ``by_normal``: the object-space unit normal mapped to [0, 1], n·0.5 + 0.5, alpha 1;
    - ``by_position``: the object-space position mapped to [0, 1] by the mesh's bounding box, per axis
      (p − min) / (max − min) (0.5 along an axis of no extent), alpha 1;
    - four numbers: that RGBA at every vertex.
    """
    n = len(mesh.positions)
    if spec == "by_normal":
        rgb = np.asarray(mesh.normals, np.float64) * 0.5 + 0.5
    elif spec == "by_position":
        p = np.asarray(mesh.positions, np.float64)
        lo, hi = p.min(axis=0), p.max(axis=0)
        extent = hi - lo
        rgb = np.where(extent > 0, (p - lo) / np.where(extent > 0, extent, 1.0), 0.5)
    else:
        rgba = np.asarray(spec, np.float64).reshape(-1)
        if rgba.size != 4:
            raise MeshError(f"vertex_colors: expected by_normal, by_position or [r, g, b, a], got {spec!r}")
        return dataclasses.replace(mesh, colors=np.ascontiguousarray(np.tile(rgba, (n, 1)), dtype=np.float32))
    colors = np.c_[np.clip(rgb, 0.0, 1.0), np.ones(n)]
    return dataclasses.replace(mesh, colors=np.ascontiguousarray(colors, dtype=np.float32))


def _unit(v: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(length > 0, length, 1.0)


def _triangle_tangents(positions, texcoords, indices):
    """Per vertex, the sum of its triangles' ∂P/∂u and ∂P/∂v (Lengyel), weighted by the triangles' areas."""
    idx = indices.astype(np.int64)
    p0, p1, p2 = (positions[idx[:, k]] for k in range(3))
    t0, t1, t2 = (texcoords[idx[:, k]] for k in range(3))
    e1, e2 = p1 - p0, p2 - p0
    d1, d2 = t1 - t0, t2 - t0
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    ok = np.abs(det) > 1e-12  # a triangle whose UVs have no area says nothing about the tangent
    r = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)[:, None]
    area = np.linalg.norm(np.cross(e1, e2), axis=1)[:, None]
    du = _unit((e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * r) * area
    dv = _unit((e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * r) * area
    tangents, bitangents = np.zeros_like(positions), np.zeros_like(positions)
    for k in range(3):
        np.add.at(tangents, idx[:, k], du)
        np.add.at(bitangents, idx[:, k], dv)
    return tangents, bitangents


def _orthogonal_tangents(normals, tangents, bitangents) -> np.ndarray:
    """(n, 4): the tangent made orthogonal to the normal (Gram-Schmidt), w = sign of the bitangent."""
    t = tangents - normals * np.sum(normals * tangents, axis=1, keepdims=True)
    fallback = np.cross(normals, np.where(np.abs(normals[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]]))
    t = np.where(np.linalg.norm(t, axis=1, keepdims=True) > 1e-9, t, fallback)  # no UV direction: any perpendicular
    t = _unit(t)
    w = np.where(np.sum(np.cross(normals, t) * bitangents, axis=1) < 0.0, -1.0, 1.0)
    return np.ascontiguousarray(np.c_[t, w], dtype=np.float32)


def uv_sphere(stacks: int = 32, slices: int = 64, radius: float = 1.0) -> Mesh:
    """A latitude/longitude sphere; the seam column is duplicated so texcoords wrap."""
    if stacks < 2 or slices < 3:
        raise MeshError("uv_sphere needs stacks >= 2 and slices >= 3")
    theta = np.linspace(0.0, math.pi, stacks + 1)  # from the north pole
    phi = np.linspace(0.0, 2.0 * math.pi, slices + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    n = np.stack([np.sin(t) * np.sin(p), np.cos(t), np.sin(t) * np.cos(p)], axis=-1).reshape(-1, 3)
    uv = np.stack([p / (2 * math.pi), 1.0 - t / math.pi], axis=-1).reshape(-1, 2)
    # ∂P/∂u along the parallel (defined at the poles too); ∂P/∂v = -∂P/∂theta, towards the north pole
    du = np.stack([np.cos(p), np.zeros_like(p), -np.sin(p)], axis=-1).reshape(-1, 3)
    dv = -np.stack([np.cos(t) * np.sin(p), -np.sin(t), np.cos(t) * np.cos(p)], axis=-1).reshape(-1, 3)
    idx = []
    row = slices + 1
    for i in range(stacks):
        for j in range(slices):
            a, b = i * row + j, i * row + j + 1
            c, d = (i + 1) * row + j, (i + 1) * row + j + 1
            if i != 0:
                idx.append((a, c, b))
            if i != stacks - 1:
                idx.append((b, c, d))
    return _finish(f"uv_sphere_{stacks}x{slices}", n * radius, n, idx, uv, du, dv)


def torus(major_radius: float = 1.0, minor_radius: float = 0.4, major_segments: int = 64,
          minor_segments: int = 32) -> Mesh:
    """A torus around the y axis."""
    if major_segments < 3 or minor_segments < 3:
        raise MeshError("torus needs at least 3 segments each way")
    u = np.linspace(0.0, 2 * math.pi, major_segments + 1)
    v = np.linspace(0.0, 2 * math.pi, minor_segments + 1)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    centre = np.stack([np.cos(uu), np.zeros_like(uu), np.sin(uu)], axis=-1) * major_radius
    normal = np.stack([np.cos(vv) * np.cos(uu), np.sin(vv), np.cos(vv) * np.sin(uu)], axis=-1)
    pos = centre + minor_radius * normal
    uv = np.stack([uu / (2 * math.pi), vv / (2 * math.pi)], axis=-1)
    du = np.stack([-np.sin(uu), np.zeros_like(uu), np.cos(uu)], axis=-1)  # around the main ring
    dv = np.stack([-np.sin(vv) * np.cos(uu), np.cos(vv), -np.sin(vv) * np.sin(uu)], axis=-1)  # around the tube
    row = minor_segments + 1
    idx = []
    for i in range(major_segments):
        for j in range(minor_segments):
            a, b = i * row + j, i * row + j + 1
            c, d = (i + 1) * row + j, (i + 1) * row + j + 1
            idx += [(a, b, c), (b, d, c)]
    return _finish(f"torus_{major_segments}x{minor_segments}", pos.reshape(-1, 3), normal.reshape(-1, 3),
                   idx, uv.reshape(-1, 2), du.reshape(-1, 3), dv.reshape(-1, 3))


_CUBE_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=np.float64)
_CUBE_FACES = [  # quads, counter-clockwise seen from outside
    (0, 1, 3, 2), (4, 6, 7, 5),  # -x, +x
    (0, 4, 5, 1), (2, 3, 7, 6),  # -y, +y
    (0, 2, 6, 4), (1, 5, 7, 3),  # -z, +z
]


def _cube(name: str, size: float, smooth: bool) -> Mesh:
    """Four vertices per face with UVs (0,0) (1,0) (1,1) (0,1) around it; normals out of the corners
    (``smooth``) or of the faces."""
    pos: list[np.ndarray] = []
    nrm: list[np.ndarray] = []
    uv: list[tuple[float, float]] = []
    du: list[np.ndarray] = []
    dv: list[np.ndarray] = []
    idx: list[tuple[int, int, int]] = []
    for a, b, c, d in _CUBE_FACES:
        corners = _CUBE_CORNERS[[a, b, c, d]]
        face_normal = np.cross(corners[1] - corners[0], corners[3] - corners[0])
        base = len(pos)
        for k, corner in enumerate(corners):
            pos.append(corner * (size / 2.0))
            nrm.append(corner if smooth else face_normal)
            uv.append(((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))[k])
            du.append(corners[1] - corners[0])
            dv.append(corners[3] - corners[0])
        idx += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return _finish(name, pos, nrm, idx, uv, du, dv)


def smooth_cube(size: float = 1.0) -> Mesh:
    """A cube whose corner normals point out of the corners.

    Across a face the interpolated normal swings by 70 degrees and shrinks to 58 % of
    unit length at the centre, so a shader that does not re-normalise it shows at once.
    """
    return _cube("smooth_cube", size, smooth=True)


def box(size: float = 1.0) -> Mesh:
    """A cube with flat faces: per-face normals, UVs and tangents (a normal map's plainest test)."""
    return _cube("box", size, smooth=False)


def _read_text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise MeshError(f"{path}: cannot read model ({exc.strerror})") from None


class _VertexColors:
    """The colours of an OBJ file's ``v`` records: ``v x y z r g b`` (6 numbers, each colour 0 to 1, alpha 1)
    gives one; ``v x y z`` (or ``v x y z w``) none. Every vertex gives one or none does: a file that mixes
    them is refused on the first line that differs from the first vertex."""

    def __init__(self, path: Path):
        self.path = path
        self.first: tuple[bool, int] | None = None  # (has a colour, line) of the first vertex
        self.colors: list[list[float]] = []

    def add(self, args: list, lineno: int, raw: str) -> None:
        has = len(args) == 6
        if self.first is None:
            self.first = (has, lineno)
        elif has != self.first[0]:
            which = "has a colour (v x y z r g b) but the first vertex (line {}) has none" if has else \
                "has no colour but the first vertex (line {}) has one (v x y z r g b)"
            raise MeshError(f"{self.path}:{lineno}: this vertex {which.format(self.first[1])}: give every vertex "
                            f"a colour, or none")
        if has:
            try:
                rgb = [float(a) for a in args[3:6]]
            except ValueError:
                raise MeshError(f"{self.path}:{lineno}: bad number in {raw.strip()!r}") from None
            if not all(0.0 <= x <= 1.0 for x in rgb):
                raise MeshError(f"{self.path}:{lineno}: a vertex colour is 0 to 1 in each of r g b, got "
                                f"{' '.join(args[3:6])}")
            self.colors.append(rgb + [1.0])

    @property
    def present(self) -> bool:
        return bool(self.first and self.first[0])


def obj_has_colors(path: Path) -> bool:
    """Whether every vertex of an OBJ file has a colour (``v x y z r g b``); MeshError naming file:line when
    some have and others not, or a colour is out of [0, 1]. Reads the ``v`` records only (for the YAML check
    of a mesh bound to the color stream, before anything is drawn)."""
    path = Path(path)
    colours = _VertexColors(path)
    for lineno, raw in enumerate(_read_text(path).splitlines(), 1):
        parts = raw.split("#", 1)[0].split()
        if parts and parts[0] == "v":
            colours.add(parts[1:], lineno, raw)
    return colours.present


def load_obj(path: Path) -> Mesh:
    """Load a Wavefront OBJ: ``v``, ``vt``, ``vn`` and polygon ``f`` records.

    Faces are fanned into triangles. A face corner without a normal gets the area-weighted
    average of its position's face normals. ``v x y z r g b`` records give vertex colours
    (every vertex, or none: :class:`_VertexColors`). Other records (``o``, ``g``, ``s``,
    ``usemtl``, ``mtllib``) are ignored. Errors name the file and line.
    """
    path = Path(path)
    text = _read_text(path)
    colours = _VertexColors(path)
    v, vt, vn = [], [], []
    corners: list[tuple[int, int, int]] = []  # (v, vt, vn), -1 where absent
    tris: list[tuple[int, int, int]] = []
    corner_index: dict[tuple[int, int, int], int] = {}

    def resolve(token: str, count: int, lineno: int, what: str) -> int:
        try:
            i = int(token)
        except ValueError:
            raise MeshError(f"{path}:{lineno}: bad {what} index {token!r}") from None
        i = i - 1 if i > 0 else count + i
        if not 0 <= i < count:
            raise MeshError(f"{path}:{lineno}: {what} index {token} out of range (have {count})")
        return i

    for lineno, raw in enumerate(text.splitlines(), 1):
        parts = raw.split("#", 1)[0].split()
        if not parts:
            continue
        tag, args = parts[0], parts[1:]
        try:
            if tag == "v":
                v.append([float(a) for a in args[:3]])
            elif tag == "vt":
                vt.append([float(a) for a in args[:2]])
            elif tag == "vn":
                vn.append([float(a) for a in args[:3]])
        except ValueError:
            raise MeshError(f"{path}:{lineno}: bad number in {raw.strip()!r}") from None
        if tag in ("v", "vn") and len(args) < 3 or tag == "vt" and len(args) < 2:
            raise MeshError(f"{path}:{lineno}: '{tag}' needs more coordinates")
        if tag == "v":
            colours.add(args, lineno, raw)
        if tag != "f":
            continue
        if len(args) < 3:
            raise MeshError(f"{path}:{lineno}: a face needs at least 3 corners")
        face = []
        for a in args:
            fields = a.split("/")
            key = (
                resolve(fields[0], len(v), lineno, "vertex"),
                resolve(fields[1], len(vt), lineno, "texcoord") if len(fields) > 1 and fields[1] else -1,
                resolve(fields[2], len(vn), lineno, "normal") if len(fields) > 2 and fields[2] else -1,
            )
            if key not in corner_index:
                corner_index[key] = len(corners)
                corners.append(key)
            face.append(corner_index[key])
        tris += [(face[0], face[k], face[k + 1]) for k in range(1, len(face) - 1)]
    if not tris:
        raise MeshError(f"{path}: no faces")
    vp = np.asarray(v, dtype=np.float64)
    c = np.asarray(corners)
    idx = np.asarray(tris)
    positions = vp[c[:, 0]]
    normals = np.zeros_like(positions)
    have_n = c[:, 2] >= 0
    if have_n.any():
        normals[have_n] = np.asarray(vn, dtype=np.float64)[c[have_n, 2]]
    if not have_n.all():
        tri_p = vp[c[idx, 0]]  # (m, 3, 3)
        face_n = np.cross(tri_p[:, 1] - tri_p[:, 0], tri_p[:, 2] - tri_p[:, 0])
        acc = np.zeros_like(vp)
        for k in range(3):
            np.add.at(acc, c[idx[:, k], 0], face_n)
        normals[~have_n] = acc[c[~have_n, 0]]
    texcoords = None
    if vt and (c[:, 1] >= 0).all():
        texcoords = np.asarray(vt, dtype=np.float64)[c[:, 1]]
    colors = np.asarray(colours.colors, dtype=np.float64)[c[:, 0]] if colours.present else None
    return _finish(path.stem, positions, normals, idx, texcoords, colors=colors)
