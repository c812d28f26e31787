"""The YAML ``grader design`` writes: scenes to paste under an assignment's ``scenes:`` (pure).

Values are written in flow style, one key per line as the shipped assignments are written, with
numbers exactly as they were evaluated (the candidates are rounded when drawn). The same text is
what the worker parsed and graded, so the file says exactly what was measured.
"""

from __future__ import annotations

import json
import math

import yaml

import re

_PLAIN = re.compile(r"^[A-Za-z_][A-Za-z0-9_./-]*$")
_YAML11_WORDS = {"y", "n", "yes", "no", "on", "off", "true", "false", "null", "none", "nan", "inf"}
INDENT = "    "  # a scene's keys, under "  - " (the shipped files' layout)


def flow(value) -> str:
    """Plain data as one line of YAML flow style (strings double-quoted, floats exact)."""
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(flow(v) for v in value) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"not a finite number: {value!r}")
        return repr(value)
    if isinstance(value, int):
        return str(value)
    text = str(value)
    if _PLAIN.match(text) and text.lower() not in _YAML11_WORDS:
        return text  # a word YAML reads back as this string (names, kinds, file paths)
    return json.dumps(text, ensure_ascii=False)  # a JSON string is a YAML double-quoted scalar


def scene_block(scene: dict, comments=()) -> str:
    """One scene as "  - name: ..." lines, ``comments`` (lines) after the name."""
    keys = list(scene)
    lines = [f"  - name: {flow(scene['name'])}"]
    lines += [f"{INDENT}# {c}" for c in comments]
    lines += [f"{INDENT}{k}: {flow(scene[k])}" for k in keys if k != "name"]
    return "\n".join(lines) + "\n"


def assignment_text(doc: dict, blocks: list[str]) -> str:
    """The assignment file with its scenes replaced by ``blocks`` (what the worker parses)."""
    head = {k: v for k, v in doc.items() if k != "scenes"}
    return yaml.safe_dump(head, sort_keys=False, allow_unicode=True, width=10_000) + "scenes:\n" + "".join(blocks)
