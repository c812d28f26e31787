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

