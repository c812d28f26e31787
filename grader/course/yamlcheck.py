"""The YAML a course is written in, read safely and checked, with every error naming file:line.

Every reader of a course's files goes through here: the assignment files (grader/course/parse.py),
the corpus' ``case.yaml`` and ``template.yaml`` (grader/corpus.py), ``claims.yaml``
(grader/calibrate/claims.py). YAML is read with ``yaml.SafeLoader`` (never the full loader: a TA's
file must not run code); each mapping is a :class:`Map`, which remembers the line of each key, and a
:class:`Checker` reads typed values out of it, so a mistake is reported as
``file:line: scenes[2].light.position: ...``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

import yaml


class SceneError(ValueError):
    """A YAML file that does not describe a valid assignment; the message names file and line."""


# --------------------------------------------------------------------------- YAML with lines

class Map(dict):
    """A mapping that remembers the line of each key (1-based) for error messages."""

    line = 0
    key_lines: dict


# libyaml's parser when PyYAML has it (its wheels do): the same safe constructors and line
# marks, and 8x faster (55 against 7 ms for the four assignment files every worker reads at start)
if TYPE_CHECKING:  # the type checker sees the Python loader, whose methods the C one shares
    _SafeLoader = yaml.SafeLoader
else:
    _SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _LineLoader(_SafeLoader):
    pass


def _construct_map(loader, node):
    loader.flatten_mapping(node)
    m = Map()
    m.line = node.start_mark.line + 1
    m.key_lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, (str, int, float, bool)) or key is None:
            raise SceneError(f"line {key_node.start_mark.line + 1}: keys must be plain words")
        if key in m:
            raise SceneError(f"line {key_node.start_mark.line + 1}: key {key!r} given twice")
        m[key] = loader.construct_object(value_node, deep=True)
        m.key_lines[key] = key_node.start_mark.line + 1
    return m


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_map)


def load_yaml(path: Path, content: str | None = None):
    """Safe-load a YAML file (or ``content`` as if it were that file); syntax errors become SceneError with file:line."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8") if content is None else content
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError(f"{path}: cannot read ({exc})") from None
    try:
        return yaml.load(text, Loader=_LineLoader)  # noqa: S506 - a SafeLoader subclass
    except SceneError as exc:
        raise SceneError(f"{path}:{str(exc)[5:]}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{path}:{mark.line + 1}" if mark else str(path)
        problem = getattr(exc, "problem", None) or str(exc)
        if isinstance(exc, yaml.constructor.ConstructorError) and "constructor for the tag" in problem:
            tag = problem.split("tag", 1)[1].strip(" '").replace("tag:yaml.org,2002:", "!!")
            raise SceneError(f"{where}: the YAML tag {tag} is not allowed: assignment files hold plain data "
                             f"(they are read with the safe loader, so a tag never runs code)") from None
        raise SceneError(f"{where}: YAML syntax error: {problem}") from None


# --------------------------------------------------------------------------- validation

class Checker:
    """Reads typed values out of the loaded YAML, raising SceneError with file:line:path."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, where: str, line: int, message: str) -> NoReturn:
        raise SceneError(f"{self.path}:{line}: {where}: {message}")

    def line_of(self, parent, key) -> int:
        if isinstance(parent, Map):
            return parent.key_lines.get(key, parent.line)
        return 0

    def get(self, parent, key, where, kind, default=..., line=0):
        if not isinstance(parent, dict) or key not in parent:
            if default is ...:
                self.fail(where, getattr(parent, "line", line), f"missing required key '{key}'")
            return default
        value = parent[key]
        here = f"{where}.{key}" if where else key
        return kind(self, value, here, self.line_of(parent, key))

    def no_unknown(self, m, allowed, where):
        for key in m:
            if key not in allowed:
                self.fail(where or "top level", self.line_of(m, key),
                          f"unknown key '{key}' (allowed: {', '.join(sorted(allowed)) or 'none here'})")


def number(c, v, where, line, lo=-math.inf, hi=math.inf, integer=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
        c.fail(where, line, f"expected {'an integer' if integer else 'a number'}, got {v!r}")
    if not math.isfinite(v) or not lo <= v <= hi:
        c.fail(where, line, f"{v!r} is outside [{lo}, {hi}]")
    return v


def num(lo=-math.inf, hi=math.inf):
    return lambda c, v, w, ln: float(number(c, v, w, ln, lo, hi))


def integer(lo=-math.inf, hi=math.inf):
    return lambda c, v, w, ln: int(number(c, v, w, ln, lo, hi, integer=True))


def vec(n_allowed, lo=-math.inf, hi=math.inf):
    def read(c, v, where, line):
        if not isinstance(v, list) or len(v) not in n_allowed:
            c.fail(where, line, f"expected a list of {' or '.join(map(str, n_allowed))} numbers, got {v!r}")
        return tuple(float(number(c, x, f"{where}[{i}]", line, lo, hi)) for i, x in enumerate(v))
    return read


def text(c, v, where, line):
    if not isinstance(v, str) or not v.strip():
        c.fail(where, line, f"expected text, got {v!r}")
    return v.strip()


def boolean(c, v, where, line):
    if not isinstance(v, bool):
        c.fail(where, line, f"expected true or false, got {v!r}")
    return v


def mapping(c, v, where, line):
    if not isinstance(v, dict):
        c.fail(where, line, f"expected a mapping, got {type(v).__name__}")
    return v


def color(c, v, where, line):
    rgb = vec((3, 4), 0.0, 100.0)(c, v, where, line)
    return rgb[:3] + (rgb[3] if len(rgb) == 4 else 1.0,)


def deep_merge(base, over):
    if isinstance(base, dict) and isinstance(over, dict):
        out = Map(base)
        out.line = getattr(over, "line", getattr(base, "line", 0))
        out.key_lines = {**getattr(base, "key_lines", {}), **getattr(over, "key_lines", {})}
        for k, v in over.items():
            out[k] = deep_merge(base[k], v) if k in base else v
        return out
    return over


# a scene key that replaces the other one of its pair: a scene's lights: drops the defaults' light: (and back)
_EITHER = {"light": "lights", "lights": "light"}
_TEXTURE_SOURCES = ("file", "procedural", "cube")


def _texture_source(spec) -> tuple:
    """What a ``textures:`` entry is made from: () when it names no source (it only changes settings)."""
    if not isinstance(spec, dict):
        return ()
    return tuple((k, spec[k] if k == "procedural" else None) for k in _TEXTURE_SOURCES if k in spec)


def _replaces(key, base, over) -> bool:
    """Whether ``over`` (a scene's value of ``key``) replaces ``base`` (the defaults') whole instead of
    being merged into it: a mesh of another ``kind``; a texture made from another source."""
    if not isinstance(base, dict) or not isinstance(over, dict):
        return True
    if key == "mesh":
        return "kind" in over and over["kind"] != base.get("kind")
    if key == "texture":
        return bool(_texture_source(over)) and _texture_source(over) != _texture_source(base)
    return False


def _copy(m, keys) -> Map:
    """The mapping ``m`` with only ``keys``, keeping its lines."""
    out = Map({k: m[k] for k in keys})
    out.line = getattr(m, "line", 0)
    out.key_lines = dict(getattr(m, "key_lines", {}))
    return out


def merge_scene(base, over):
    """A scene over the assignment's ``defaults:`` (or an animation frame's override over its scene):
    merged deeply, a scene's value overriding single keys, except where that would mix two kinds of
    thing (docs/assignments.md, "Defaults"): a ``mesh:`` of another ``kind`` replaces the default mesh
    whole, a ``textures:`` entry made from another source (``file:``, ``cube:``, another ``procedural:``)
    replaces that entry, ``light:`` replaces the defaults' ``lights:`` and ``lights:`` their ``light:``;
    lists (``lights:``, ``rotate:``, ...) are always replaced whole."""
    if not isinstance(base, dict) or not isinstance(over, dict):
        return over
    out = _copy(base, [k for k in base if _EITHER.get(k) not in over])
    out.line = getattr(over, "line", out.line)
    out.key_lines.update(getattr(over, "key_lines", {}))
    for k, v in over.items():
        if k not in out:
            out[k] = v
        elif k == "mesh" and _replaces("mesh", out[k], v):
            out[k] = v
        elif k == "textures" and isinstance(out[k], dict) and isinstance(v, dict):
            textures = _copy(v, v)  # the scene's lines: its own entries' errors point at the scene
            for name, spec in out[k].items():
                if name not in v:
                    textures[name] = spec
                elif not _replaces("texture", spec, v[name]):
                    textures[name] = deep_merge(spec, v[name])
            out[k] = textures
        else:
            out[k] = deep_merge(out[k], v)
    return out
