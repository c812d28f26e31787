"""The strict undefined-behaviour probe: recompile a fragment shader so undefined maths shows.

GLSL leaves ``pow(x, y)`` undefined for x < 0 and for x = 0, y <= 0, and ``normalize`` of
a zero vector undefined; Mesa returns NaN for both and its ``max()`` returns the other
argument when one is NaN (measured on llvmpipe: pow(-0.5, 3) = NaN, max(NaN, 0) = 0), so the lecture's
``max(Ks*pow(dot(h,n),shininess)*Is, 0.0)`` renders correctly here and may not on a
student's GPU. The probe makes those operations visible on any driver:

1. a small GLSL-aware token rewriter (comments, strings and preprocessor lines other than
   the code they hold are kept byte for byte) renames calls of ``pow``, ``normalize``,
   ``max``, ``min`` and ``clamp`` to checking wrappers, and the student's ``main`` to
   ``_ub_student_main``;
2. the wrappers (every float, int and uint overload of GLSL 3.30, section 8) are inserted
   right after the ``#version`` line, followed by ``#line`` so the driver's messages keep
   the student's numbering (GLSL 3.30 3.3: the line after ``#line N`` is line N);
3. a new ``main`` calls the student's and, when a wrapper saw an undefined operation, writes
   a sentinel colour ``(-4096, flags, -4096)`` to the student's output. The float
   framebuffer keeps it exactly (grader.gl Frame.color is unclamped), so
   :func:`decode` counts pixels per operation.

References
----------
The OpenGL Shading Language 3.30, sections 3.3 (``#line``) and 8.2/8.3 (pow, normalize,
min, max, clamp: "Results are undefined if x < 0. Results are undefined if x = 0 and y <= 0.").
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from .glsl import source_version
from .interface import is_legacy

SENTINEL = -4096.0  # red of a probed pixel that did undefined maths
# green = flags + 64 * (line * 8 + bit) of its last undefined operation (exact in float32 below 2^24)
SITE_BASE = -8192.0  # blue = SITE_BASE - (line * 64 + bit) of its first undefined operation

# flag bit -> (operation, what is undefined); the order is the report's order
OPERATIONS = {
    1: ("pow", "pow(x, y) with x < 0"),
    2: ("pow", "pow(0, y) with y <= 0"),
    4: ("normalize", "normalize() of a zero-length vector"),
    8: ("max", "max() given a NaN argument (the NaN is swallowed on some drivers, kept on others)"),
    16: ("min", "min() given a NaN argument"),
    32: ("clamp", "clamp() given a NaN argument"),
}

REWRITTEN = ("pow", "normalize", "max", "min", "clamp")

_FLOAT_TYPES = (("float", 1), ("vec2", 2), ("vec3", 3), ("vec4", 4))
_INT_TYPES = (("int", 1, "ivec"), ("uint", 1, "uvec"))


class ProbeError(ValueError):
    """The shader cannot be instrumented (no #version line, no fragment output)."""


# --------------------------------------------------------------------------- tokens

_TOKEN_RE = re.compile(
    r"(?P<comment>//[^\n]*|/\*.*?(?:\*/|\Z))"
    r"|(?P<string>\"(?:[^\"\\\n]|\\.)*\"?)"
    r"|(?P<ident>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<number>\d[\w.]*|\.\d[\w.]*)"
    r"|(?P<space>\s+)"
    r"|(?P<punct>.)",
    re.S,
)


def tokens(text: str) -> list[tuple[str, str]]:
    """(kind, text) pairs that concatenate back to ``text`` exactly."""
    # every alternative of the pattern is a named group, so lastgroup is never None here
    return [(m.lastgroup or "", m.group()) for m in _TOKEN_RE.finditer(text)]


def _next_code(toks, i):
    """Index of the next token after i that is neither space nor comment (or len)."""
    j = i + 1
    while j < len(toks) and toks[j][0] in ("space", "comment"):
        j += 1
    return j


def _prev_code(toks, i):
    j = i - 1
    while j >= 0 and toks[j][0] in ("space", "comment"):
        j -= 1
    return j


def rewrite_calls(text: str, first_line: int = 1) -> str:
    """Rename calls of the checked built-ins and the identifier ``main``; keep everything else.

    ``pow(x, y)`` on line L becomes ``_ub_pow(L, x, y)``: the wrapper learns its call site,
    so a finding can name the student's line (``first_line`` is the number of text's first line).
    """
    toks = tokens(text)
    out, line, site_at = [], first_line, {}
    for i, (kind, tok) in enumerate(toks):
        if kind == "ident":
            if tok in REWRITTEN:
                j, p = _next_code(toks, i), _prev_code(toks, i)
                if j < len(toks) and toks[j][1] == "(" and not (p >= 0 and toks[p][1] == "."):
                    tok = f"_ub_{tok}"
                    site_at[j] = line
            elif tok == "main":
                tok = "_ub_student_main"
        elif i in site_at:
            tok = f"({site_at.pop(i)}, "
        out.append(tok)
        line += tok.count("\n")
    return "".join(out)


def fragment_output(text: str) -> tuple[str, str]:
    """(type, name) of the shader's ``out`` variable at global scope (vec4 or vec3)."""
    toks = [t for t in tokens(text) if t[0] not in ("space", "comment")]
    depth = 0
    for i, (_, tok) in enumerate(toks):
        if tok in "({[":
            depth += 1
        elif tok in ")}]":
            depth -= 1
        elif tok == "out" and depth == 0:
            j = i + 1
            while j < len(toks) and toks[j][1] in ("smooth", "flat", "noperspective", "highp", "mediump", "lowp"):
                j += 1
            if j + 1 < len(toks) and toks[j][1] in ("vec4", "vec3") and toks[j + 1][0] == "ident":
                return toks[j][1], toks[j + 1][1]
    raise ProbeError("the fragment shader declares no 'out vec4' (or vec3) colour at global scope")


# --------------------------------------------------------------------------- wrappers

def _each(n: int, expr: str) -> str:
    """A boolean over components: ``expr`` uses {x} for the component access."""
    if n == 1:
        return expr.format(i="")
    return " || ".join(f"({expr.format(i=f'[{k}]')})" for k in range(n))


def wrappers() -> str:
    # _ub_first = site * 64 + bit of the first undefined operation in this fragment
    # and _ub_last = site * 8 + bit of the last one (the NaN that max() swallowed comes after its cause)
    lines = ["int _ub_flags = 0;", "int _ub_first = 0;", "int _ub_last = 0;",
             "void _ub_mark(int flag, int bit, int site) { if (_ub_flags == 0) _ub_first = site * 64 + bit; "
             "_ub_last = min(site, 32767) * 8 + bit; _ub_flags |= flag; }"]
    for t, n in _FLOAT_TYPES:
        neg = _each(n, "x{i} < 0.0")
        zero = _each(n, "x{i} == 0.0 && y{i} <= 0.0")
        nan1 = "any(isnan(a))" if n > 1 else "isnan(a)"
        nanb = "any(isnan(b))" if n > 1 else "isnan(b)"
        nanc = "any(isnan(c))" if n > 1 else "isnan(c)"
        lines += [
            f"{t} _ub_pow(int s, {t} x, {t} y) {{ if ({neg}) _ub_mark(1, 0, s); if ({zero}) _ub_mark(2, 1, s); "
            f"return pow(x, y); }}",
            f"{t} _ub_normalize(int s, {t} x) {{ if (dot(x, x) == 0.0) _ub_mark(4, 2, s); return normalize(x); }}",
            f"{t} _ub_max(int s, {t} a, {t} b) {{ if ({nan1} || {nanb}) _ub_mark(8, 3, s); return max(a, b); }}",
            f"{t} _ub_min(int s, {t} a, {t} b) {{ if ({nan1} || {nanb}) _ub_mark(16, 4, s); return min(a, b); }}",
            f"{t} _ub_clamp(int s, {t} a, {t} b, {t} c) {{ if ({nan1} || {nanb} || {nanc}) _ub_mark(32, 5, s); "
            f"return clamp(a, b, c); }}",
        ]
        if n > 1:
            lines += [
                f"{t} _ub_max(int s, {t} a, float b) {{ if ({nan1} || isnan(b)) _ub_mark(8, 3, s); "
                f"return max(a, b); }}",
                f"{t} _ub_min(int s, {t} a, float b) {{ if ({nan1} || isnan(b)) _ub_mark(16, 4, s); "
                f"return min(a, b); }}",
                f"{t} _ub_clamp(int s, {t} a, float b, float c) {{ if ({nan1} || isnan(b) || isnan(c)) "
                f"_ub_mark(32, 5, s); return clamp(a, b, c); }}",
            ]
    for scalar, _, prefix in _INT_TYPES:  # integers have no NaN: pass through, so the program still builds
        for t in (scalar, f"{prefix}2", f"{prefix}3", f"{prefix}4"):
            for fn in ("max", "min"):
                lines.append(f"{t} _ub_{fn}(int s, {t} a, {t} b) {{ return {fn}(a, b); }}")
                if t != scalar:
                    lines.append(f"{t} _ub_{fn}(int s, {t} a, {scalar} b) {{ return {fn}(a, b); }}")
            lines.append(f"{t} _ub_clamp(int s, {t} a, {t} b, {t} c) {{ return clamp(a, b, c); }}")
            if t != scalar:
                lines.append(f"{t} _ub_clamp(int s, {t} a, {scalar} b, {scalar} c) {{ return clamp(a, b, c); }}")
    return "\n".join(lines)


_VERSION_LINE_RE = re.compile(r"^[ \t]*#[ \t]*version\b[^\n]*$", re.M)
_LOW_PRECISION_RE = re.compile(r"\bprecision\s+(lowp|mediump)\s+(float|int)\s*;")
_EXTENSION_LINE_RE = re.compile(r"^[ \t]*#[ \t]*extension\b[^\n]*$", re.M)


def instrument(fragment_source: str) -> str:
    """The probed fragment shader: same behaviour, plus the sentinel where maths was undefined."""
    version = source_version(fragment_source)
    if is_legacy(version):  # no uint overloads to wrap, no `out` colour to write the sentinel to
        raise ProbeError(f"the probe instruments GLSL 3.30 and GLSL ES 3.00 or newer; this shader is "
                         f"{'GLSL ES 1.00' if version == '100' else 'GLSL ' + version[0] + '.' + version[1:]}")
    m = _VERSION_LINE_RE.search(fragment_source)
    if not m:
        raise ProbeError("the fragment shader has no #version line")
    out_type, out_name = fragment_output(fragment_source)
    end = m.end()
    # #extension directives must come before any code: keep them above the wrappers
    for ext in _EXTENSION_LINE_RE.finditer(fragment_source, end):
        if fragment_source[end:ext.start()].strip():
            break
        end = ext.end()
    head, rest = fragment_source[:end], fragment_source[end:]
    next_line = head.count("\n") + 2  # the student's number of the line after the directives
    precision = ""
    if re.search(r"#[ \t]*version[ \t]+\d+[ \t]+es\b", m.group(0)):
        # GLSL ES: the wrappers need a default precision, and the sentinel's integers (|x| > 2048) are not
        # representable in 16 bits, which is what llvmpipe gives mediump; the probe runs the student's maths in
        # highp (it looks for undefined operations, not for the image)
        precision = "precision highp float;\nprecision highp int;\n"
        rest = _LOW_PRECISION_RE.sub(lambda p: p.group(0).replace(p.group(1), "highp"), rest)
    body = rewrite_calls(rest, next_line - 1)  # rest starts with the newline ending the last directive
    sentinel = f"{SENTINEL:.1f}, float(_ub_flags + 64 * _ub_last), {SITE_BASE:.1f} - float(_ub_first)"
    value = f"vec4({sentinel}, 1.0)" if out_type == "vec4" else f"vec3({sentinel})"
    tail = (f"\nvoid main() {{ _ub_flags = 0; _ub_first = 0; _ub_last = 0; _ub_student_main(); "
            f"if (_ub_flags != 0) {out_name} = {value}; }}\n")
    return f"{head}\n{precision}{wrappers()}\n#line {next_line}{body}{tail}"


# --------------------------------------------------------------------------- reading the image

@dataclass(frozen=True)
class ProbeHit:
    flag: int
    operation: str
    description: str
    pixels: int
    lines: tuple = ()  # ((student's line, pixels), ...) where this was a pixel's first or last undefined operation


def decode(color: np.ndarray, coverage: np.ndarray) -> list[ProbeHit]:
    """Pixels per undefined operation from a probed render (float colour, no MSAA)."""
    c = np.asarray(color)
    marked = coverage & (c[..., 0] == SENTINEL) & (c[..., 2] <= SITE_BASE)
    green = np.where(marked, np.nan_to_num(c[..., 1], nan=0.0), 0.0).astype(np.int64)
    flags, last = green % 64, green // 64
    first = np.where(marked, SITE_BASE - np.nan_to_num(c[..., 2], nan=SITE_BASE), 0.0).astype(np.int64)
    first_line, first_bit = first // 64, first % 64
    last_line, last_bit = last // 8, last % 8
    hits = []
    for bit_index, (bit, (operation, description)) in enumerate(OPERATIONS.items()):
        count = int(((flags & bit) != 0).sum())
        if count:
            at_first = marked & (first_bit == bit_index)
            at_last = marked & (last_bit == bit_index) & ~(at_first & (last_line == first_line))
            sites = np.concatenate([first_line[at_first], last_line[at_last]])
            lines, counts = np.unique(sites, return_counts=True)
            order = np.argsort(-counts, kind="stable")
            hits.append(ProbeHit(bit, operation, description, count,
                                 tuple((int(lines[k]), int(counts[k])) for k in order)))
    return hits
