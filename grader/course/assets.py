"""The files an assignment names, read: its PNG textures (decoded here), its OBJ models, and their digests.

A texture or a mesh is identified by its files' bytes (their SHA-256 enters the scene's hash:
docs/architecture.md, "Identity"), never by pixels or vertices computed from them. The ``mesh:`` and
``textures:`` keys are checked here, with file:line errors (grader/course/yamlcheck.py); the OBJ parser
itself is grader/meshes.py's, the procedural textures grader/textures.py's.
"""

from __future__ import annotations

import functools
import hashlib
import json
from pathlib import Path

import numpy as np

from ..meshes import VERTEX_COLORS, MeshError, obj_has_colors
from ..textures import (CUBE_FACES, FILTERS, MAX_TEXTURE_SIZE, PROCEDURAL_2D, PROCEDURAL_CUBE, WRAPS, Texture,
                        TextureError, procedural)
from .model import MeshSpec
from .yamlcheck import boolean, integer, mapping, num, text, vec

TEXTURE_PARAMS = {"size", "cells", "colors", "height", "direction"}


def digest(path: Path) -> str:
    """The SHA-256 of a file's bytes: what identifies a model or an image a scene reads."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def read_png(path: Path) -> np.ndarray:
    """A PNG as uint8 RGBA (h, w, 4); TextureError naming the file when it cannot be read."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as im:
            if im.format != "PNG":
                raise TextureError(f"{path}: not a PNG file (found {im.format})")
            w, h = im.size
            if not (1 <= w <= MAX_TEXTURE_SIZE and 1 <= h <= MAX_TEXTURE_SIZE):
                raise TextureError(f"{path}: {w}×{h} pixels; textures are 1 to {MAX_TEXTURE_SIZE} pixels a side")
            return np.asarray(im.convert("RGBA"), dtype=np.uint8).copy()
    except (OSError, UnidentifiedImageError) as exc:
        raise TextureError(f"{path}: cannot read the image ({exc})") from None


def read_texture(c, v, where, line, base: Path) -> Texture:
    """A ``textures:`` entry: a PNG file, six for a cube map, or a procedural image, with its sampler settings."""
    mapping(c, v, where, line)
    c.no_unknown(v, {"file", "procedural", "cube", "wrap", "filter", "mipmaps", "srgb"} | TEXTURE_PARAMS, where)
    sources = [k for k in ("file", "procedural", "cube") if k in v]
    if len(sources) != 1:
        c.fail(where, getattr(v, "line", line), "give one of 'file:' (a PNG), 'procedural:' or 'cube:' (six faces)")
    wrap = c.get(v, "wrap", where, text, "repeat")
    filt = c.get(v, "filter", where, text, "linear")
    if wrap not in WRAPS:
        c.fail(f"{where}.wrap", c.line_of(v, "wrap"), f"one of {', '.join(WRAPS)}")
    if filt not in FILTERS:
        c.fail(f"{where}.filter", c.line_of(v, "filter"), f"one of {', '.join(FILTERS)}")
    settings = dict(wrap=wrap, filter=filt, mipmaps=c.get(v, "mipmaps", where, boolean, False),
                    srgb=c.get(v, "srgb", where, boolean, False))

    digests = []  # of the PNG files read, in order: the texture's declared identity

    def png(rel, w, ln):
        path = (base / rel).resolve()
        if not path.is_file():
            c.fail(w, ln, f"no such image file {rel!r}")
        try:
            pixels = read_png(path)
        except TextureError as exc:
            c.fail(w, ln, str(exc))
        digests.append(digest(path))
        return pixels

    if "file" in v:
        rel = c.get(v, "file", where, text)
        return Texture("2d", png(rel, f"{where}.file", c.line_of(v, "file")), source=f"file {rel}",
                       declared="png:" + digests[0], **settings)
    if "cube" in v:
        faces = c.get(v, "cube", where, mapping)
        c.no_unknown(faces, set(CUBE_FACES), f"{where}.cube")
        missing = [f for f in CUBE_FACES if f not in faces]
        if missing:
            c.fail(f"{where}.cube", faces.line, f"missing faces {', '.join(missing)} (px nx py ny pz nz)")
        images = [png(c.get(faces, f, f"{where}.cube", text), f"{where}.cube.{f}", c.line_of(faces, f))
                  for f in CUBE_FACES]
        if len({im.shape for im in images}) != 1 or images[0].shape[0] != images[0].shape[1]:
            c.fail(f"{where}.cube", faces.line, "the six faces are square images of one size")
        return Texture("cube", np.stack(images), source="cube map of six files",
                       declared="cube:" + ",".join(digests), **settings)
    kind = c.get(v, "procedural", where, text)
    if kind not in PROCEDURAL_2D + PROCEDURAL_CUBE:
        c.fail(f"{where}.procedural", c.line_of(v, "procedural"),
               f"one of {', '.join(PROCEDURAL_2D + PROCEDURAL_CUBE)}")
    params = {}
    if "size" in v:
        if kind == "sky":
            params["size"] = c.get(v, "size", where, integer(1, MAX_TEXTURE_SIZE))
        else:
            params["size"] = c.get(v, "size", where, vec((2,), 1, MAX_TEXTURE_SIZE))
    if "cells" in v:
        params["cells"] = c.get(v, "cells", where, integer(1, 1024))
    if "height" in v:
        params["height"] = c.get(v, "height", where, num(0, 100))
    if "direction" in v:
        params["direction"] = c.get(v, "direction", where, text)
        if params["direction"] not in ("u", "v"):
            c.fail(f"{where}.direction", c.line_of(v, "direction"), "u or v")
    if "colors" in v:
        raw = v["colors"]
        if not isinstance(raw, list) or len(raw) < (2 if kind != "ramp" else 1):
            c.fail(f"{where}.colors", c.line_of(v, "colors"), "expected a list of colours ([r, g, b], 0 to 1)")
        params["colors"] = [vec((3, 4), 0, 1)(c, x, f"{where}.colors[{i}]", c.line_of(v, "colors"))
                            for i, x in enumerate(raw)]
    elif kind == "ramp":
        c.fail(where, getattr(v, "line", line), "a ramp needs 'colors:' (one per band)")
    extra = set(params) - {"size", "cells", "colors", "height", "direction"}
    allowed = {"checker": {"size", "cells", "colors"}, "ramp": {"size", "colors"},
               "gradient": {"size", "colors", "direction"}, "bumps": {"size", "cells", "height"},
               "sky": {"size"}}[kind]
    for key in set(params) - allowed or extra:
        c.fail(f"{where}.{key}", c.line_of(v, key), f"a {kind} texture takes {', '.join(sorted(allowed))}")
    return Texture("cube" if kind in PROCEDURAL_CUBE else "2d", procedural(kind, params),
                   source=f"procedural {kind}",
                   declared="procedural:" + json.dumps([kind, params], sort_keys=True), **settings)


def read_textures(c, v, where, line, base: Path, inherited: tuple = ()) -> tuple:
    """``textures:`` of the assignment or a scene: {name: spec}; a scene's override the assignment's by name."""
    mapping(c, v, where, line)
    out = dict(inherited)
    for name, spec in v.items():
        if not isinstance(name, str) or not name.isidentifier():
            c.fail(where, c.line_of(v, name), f"{name!r}: texture names are words (letters, digits, _)")
        out[name] = read_texture(c, spec, f"{where}.{name}", c.line_of(v, name), base)
    return tuple(sorted(out.items()))


def _vertex_colors(c, v, where, line):
    """``vertex_colors: by_normal | by_position | [r, g, b] | [r, g, b, a]`` (meshes.with_vertex_colors)."""
    if isinstance(v, str):
        if v not in VERTEX_COLORS:
            c.fail(where, line, f"expected {' or '.join(VERTEX_COLORS)}, or a colour [r, g, b(, a)], got {v!r}")
        return v
    if not isinstance(v, list):
        c.fail(where, line, f"expected {' or '.join(VERTEX_COLORS)}, or a colour [r, g, b(, a)], got {v!r}")
    rgba = vec((3, 4), 0.0, 1.0)(c, v, where, line)
    return rgba[:3] + (rgba[3] if len(rgba) == 4 else 1.0,)


def read_mesh(c, v, where, line, base: Path) -> MeshSpec:
    """A ``mesh:`` (a scene's, or one of ``design: meshes:``): a built-in shape and its parameters, or an
    OBJ file (read when drawn: grader/meshes.py) and its digest; and, on any of them, ``vertex_colors:``."""
    mapping(c, v, where, line)
    kind = c.get(v, "kind", where, text)
    allowed = {"uv_sphere": {"stacks", "slices", "radius"},
               "torus": {"major_radius", "minor_radius", "major_segments", "minor_segments"},
               "cube": {"size"}, "box": {"size"}, "obj": {"file"}}
    if kind not in allowed:
        c.fail(f"{where}.kind", c.line_of(v, "kind"), f"unknown mesh kind {kind!r} (one of {', '.join(allowed)})")
    c.no_unknown(v, allowed[kind] | {"kind", "vertex_colors"}, where)
    colours = c.get(v, "vertex_colors", where, _vertex_colors, None)
    if kind == "obj":
        rel = c.get(v, "file", where, text)
        f = (base / rel).resolve()
        if not f.is_file():
            c.fail(f"{where}.file", c.line_of(v, "file"), f"no such model file {rel!r}")
        return MeshSpec("obj", (), f, digest(f), vertex_colors=colours)
    params = {}
    for key in sorted(allowed[kind]):
        if key in v:
            integral = key in ("stacks", "slices", "major_segments", "minor_segments")
            params[key] = c.get(v, key, where, integer(2, 4096) if integral else num(1e-6, 1e6))
    return MeshSpec(kind, tuple(sorted(params.items())), vertex_colors=colours)


@functools.lru_cache(maxsize=64)
def _obj_colors(path: str, file_digest: str) -> bool | str:
    """Whether the OBJ file has vertex colours, or why it cannot be read (its file:line), by its bytes' digest."""
    try:
        return obj_has_colors(Path(path))
    except MeshError as exc:
        return str(exc)


def mesh_colors(spec: MeshSpec) -> bool:
    """Whether a mesh has the color stream: its ``vertex_colors:``, or an OBJ file whose every vertex is
    ``v x y z r g b``. MeshError (the OBJ file's file:line) for a file that gives some vertices a colour
    and others none, or a colour outside [0, 1]."""
    if spec.vertex_colors is not None:
        return True
    if spec.kind != "obj":
        return False
    assert spec.file is not None  # kind obj: the YAML's file
    found = _obj_colors(str(spec.file), spec.file_digest)
    if isinstance(found, str):
        raise MeshError(found)
    return found

