"""A student's GLSL source before and after the driver sees it.

``prepare_source`` turns a file's bytes into text the driver can take (or a clear error
naming the file and line); ``driver_messages`` turns a driver's compile log back into
messages on the student's own file and lines, in Mesa's ``0:16(2): error:`` and
NVIDIA's ``0(16) : error C0000:`` formats, whatever the grader prepended (it restores
the numbering with ``#line``, and subtracts any known offset as a second guard).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from .interface import InterfaceError, normalise_version

# Shaders for these exercises are 1-3 KB; 256 KiB is two orders of magnitude more and
# keeps a hostile multi-megabyte file away from the driver (docs/security.md).
MAX_SOURCE_BYTES = 256 * 1024
DEFAULT_VERSIONS = ("330 core",)  # an assignment's interface.glsl names its own

_VERSION_RE = re.compile(r"^\s*#\s*version\s+(\d+)\s*(\w+)?\s*$")
_MESA_RE = re.compile(r"^\s*(\d+):(\d+)\((\d+)\):\s*(error|warning|preprocessor error)\s*:?\s*(.*)$", re.I)
_NVIDIA_RE = re.compile(r"^\s*(\d+)\((\d+)\)\s*:\s*(error|warning)\s*(C\d+)?\s*:?\s*(.*)$", re.I)
_AMD_RE = re.compile(r"^\s*(ERROR|WARNING):\s*(\d+):(\d+):\s*(.*)$")


@dataclass(frozen=True)
class Diagnostic:
    file: str  # e.g. "shader.frag"
    line: int | None  # the student's line, 1-based
    severity: str  # error | warning
    message: str
    column: int | None = None
    # another line of the same file the message's text points at ("is a ';' missing at the end of line 22?"):
    # kept as data, so the report highlights it beside ``line`` without reading the sentence back
    related_line: int | None = None

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        tag = "" if self.severity == "error" else "warning: "
        return f"{where}: {tag}{self.message}"

    def to_json(self) -> dict:
        d = {"file": self.file, "line": self.line, "column": self.column, "severity": self.severity,
             "message": self.message}
        if self.related_line is not None:  # additive: a document without it reads as before
            d["related_line"] = self.related_line
        return d


class SourceError(Exception):
    def __init__(self, diagnostics: list[Diagnostic]):
        super().__init__("; ".join(map(str, diagnostics)))
        self.diagnostics = diagnostics


def _blank_comments_non_ascii(text: str, filename: str) -> tuple[str, list[Diagnostic]]:
    """Replace non-ASCII characters inside comments with spaces; report those outside.

    GLSL's character set is ASCII; an accented name in a comment (or a Latin-1 byte that
    decoded as U+FFFD) must not fail an otherwise correct shader.
    """
    out: list[str] = []
    problems: list[Diagnostic] = []
    i, n, line = 0, len(text), 1
    in_line, in_block = False, False
    while i < n:
        ch = text[i]
        nxt = text[i + 1] if i + 1 < n else ""
        if ch == "\n":
            line += 1
            in_line = False
        elif not in_line and not in_block and ch == "/" and nxt == "/":
            in_line = True
        elif not in_line and not in_block and ch == "/" and nxt == "*":
            in_block = True
            out.append("/*")
            i += 2
            continue
        elif in_block and ch == "*" and nxt == "/":
            in_block = False
            out.append("*/")
            i += 2
            continue
        if ord(ch) > 127:
            if not (in_line or in_block) and not any(p.line == line for p in problems):
                problems.append(Diagnostic(filename, line, "error",
                                           f"non-ASCII character {ch!r} outside a comment (GLSL source is ASCII)"))
            out.append(" ")
        else:
            out.append(ch)
        i += 1
    return "".join(out), problems


def prepare_source(data: bytes, filename: str, versions=DEFAULT_VERSIONS) -> tuple[str, list[Diagnostic]]:
    """Check a shader file's bytes; return driver-ready text and warnings, or raise SourceError.

    ``versions``: the ``#version`` lines the assignment accepts, normalised ("330 core", "300 es", "100").
    The text is the student's, line for line (a WebGL 1 shader without a ``#version`` line gets its line
    from :func:`driver_source`, where it goes to the driver).
    """
    if len(data) > MAX_SOURCE_BYTES:
        raise SourceError([Diagnostic(filename, None, "error",
                                      f"file is {len(data):,} bytes; the limit is {MAX_SOURCE_BYTES:,} bytes")])
    if not data:
        raise SourceError([Diagnostic(filename, None, "error", "file is empty")])
    if not data.strip():  # bytes.strip(): ASCII spaces, tabs and line breaks
        raise SourceError([Diagnostic(filename, None, "error", "file holds only whitespace (no shader code)")])
    if b"\x00" in data:
        raise SourceError([Diagnostic(filename, None, "error", "file holds NUL bytes: it is not a text file")])
    if data.startswith(b"\xef\xbb\xbf"):  # a UTF-8 byte-order mark from a Windows editor
        data = data[3:]
    text = data.decode("utf-8", errors="replace")
    if text.count("\ufffd") > max(16, len(text) // 20):
        raise SourceError([Diagnostic(filename, None, "error", "file is not UTF-8 or ASCII text")])
    warnings = []
    if "\ufffd" in text:
        warnings.append(Diagnostic(filename, None, "warning", "bytes that are not UTF-8 were replaced by spaces"))
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    text, problems = _blank_comments_non_ascii(text, filename)
    if problems:
        raise SourceError(problems)
    version_problem = _check_version(text, filename, tuple(versions))
    if version_problem:
        raise SourceError([version_problem])
    return text, warnings


def version_directive(text: str) -> tuple[int, str] | None:
    """(line, the directive's text) of a ``#version`` line that is the source's first directive or code
    (comments may precede it); None where the first is something else, or the file holds only comments."""
    for lineno, raw in enumerate(strip_comments(text).split("\n"), 1):
        stripped = raw.strip()
        if stripped:
            return (lineno, stripped) if _VERSION_RE.match(stripped) else None
    return None


def source_version(text: str) -> str:
    """The version ``text`` is compiled as, normalised as an interface's ``glsl:`` lists it ("330 core",
    "300 es", "120", "100"). A source whose first directive or code is no ``#version`` line is WebGL 1's
    GLSL ES 1.00 ("100"): :func:`prepare_source` lets one through only where the assignment accepts "100",
    and :func:`driver_source` gives the driver its version line. A line this cannot read is returned as written."""
    found = version_directive(text)
    if found is None:
        return "100"
    m = _VERSION_RE.match(found[1])
    assert m is not None  # version_directive matched it
    written = f"{m.group(1)} {m.group(2) or ''}".strip()
    try:
        return normalise_version(written)
    except InterfaceError:
        return written


def driver_source(text: str) -> str:
    """The text the driver (and the portability check) compiles: ``text`` itself, or, for a WebGL 1 shader
    written without a ``#version`` line, ``#version 100`` and ``#line 1`` before it, so the driver reads it
    as GLSL ES 1.00 (a desktop context reads a source without one as GLSL 1.10) and every message keeps the
    student's own line numbers (under ES, the line after ``#line N`` is line N: measured on Mesa and glslang)."""
    if version_directive(text) is not None or not strip_comments(text).strip():
        return text
    return "#version 100\n#line 1\n" + text


def _check_version(text: str, filename: str, versions: tuple) -> Diagnostic | None:
    """The first directive must be one of the assignment's ``#version`` lines.

    Comments may precede it (GLSL allows that); block comments are blanked line by line.
    ``#version 330`` means ``330 core`` (the default profile since GLSL 1.50), ``#version 100`` is GLSL ES
    1.00. Where the assignment accepts ``"100"`` (WebGL 1), a shader may have no ``#version`` line at all,
    as WebGL 1 shaders are written: it is GLSL ES 1.00 (:func:`source_version`).
    """
    wanted = " or ".join(f"'#version {v}'" for v in versions)
    if not strip_comments(text).strip():
        return Diagnostic(filename, None, "error", "file holds only comments")
    found = version_directive(text)
    if found is None:
        if "100" in versions:
            return None  # WebGL 1: no #version line is GLSL ES 1.00
        lineno, stripped = next((n, ln.strip()) for n, ln in enumerate(strip_comments(text).split("\n"), 1)
                                if ln.strip())
        return Diagnostic(filename, lineno, "error", f"the shader must start with {wanted} "
                                                     f"(found {stripped[:40]!r})")
    lineno, stripped = found
    m = _VERSION_RE.match(stripped)
    assert m is not None
    version, profile = m.group(1), m.group(2)
    if version in ("100", "110", "120") and profile:  # no such version line: profiles came with GLSL 1.50
        return Diagnostic(filename, lineno, "error", f"'#version {version} {profile}' is no GLSL version line: "
                                                     f"GLSL {'ES ' if version == '100' else ''}{version[0]}."
                                                     f"{version[1:]} is written '#version {version}'")
    if source_version(text) not in versions:
        return Diagnostic(filename, lineno, "error",
                          f"unsupported '#version {version}{' ' + profile if profile else ''}': this "
                          f"assignment uses {wanted}")
    return None


def missing_semicolon_line(message: str, line: int, source: str | None) -> int | None:
    """Parsers report a missing ';' on the line after it: the 1-based line that lacks it, or None."""
    if not source or "expecting" not in message or "';'" not in message:
        return None
    lines = source.split("\n")
    k = line - 2  # 0-based index of the line before
    while k >= 0 and not re.sub(r"//.*", "", lines[k]).strip():
        k -= 1
    if k >= 0:
        prev = re.sub(r"//.*", "", lines[k]).rstrip()
        if prev and not prev.endswith((";", "{", "}", ",", "(")) and not prev.lstrip().startswith("#"):
            return k + 1
    return None


# --------------------------------------------------------------------------- "did you mean"

# The GLSL built-in functions (GLSL 4.60 ch. 8 and GLSL ES 1.00's texture2D/textureCube) and the
# constructors a shader calls like functions: what an unknown function name is compared with.
BUILTIN_FUNCTIONS = frozenset("""
radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2 log2 sqrt
inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix step smoothstep isnan
isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat fma frexp ldexp packUnorm2x16
packSnorm2x16 packUnorm4x8 packSnorm4x8 unpackUnorm2x16 unpackSnorm2x16 unpackUnorm4x8 unpackSnorm4x8
packHalf2x16 unpackHalf2x16 length distance dot cross normalize faceforward reflect refract matrixCompMult
outerProduct transpose determinant inverse lessThan lessThanEqual greaterThan greaterThanEqual equal notEqual
any all not texture textureSize textureLod textureOffset texelFetch texelFetchOffset textureProj
textureProjOffset textureLodOffset textureProjLod textureGrad textureGradOffset textureProjGrad textureGather
texture2D texture2DLod texture2DProj textureCube textureCubeLod dFdx dFdy fwidth
float int uint bool vec2 vec3 vec4 ivec2 ivec3 ivec4 uvec2 uvec3 uvec4 bvec2 bvec3 bvec4 mat2 mat3 mat4
mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4
""".split())
BUILTIN_VARIABLES = frozenset("""
gl_Position gl_PointSize gl_VertexID gl_InstanceID gl_FragCoord gl_FrontFacing gl_FragDepth gl_PointCoord
gl_FragColor gl_FragData gl_ClipDistance gl_PrimitiveID
""".split())
_TYPES = ("void|bool|int|uint|float|double|[biud]?vec[234]|d?mat[234](?:x[234])?|sampler\\w*")
# an unknown name, as each driver says it: Mesa, glslang (the Khronos validator), NVIDIA
_UNKNOWN_FUNCTION_RE = re.compile(r"no function with name '(\w+)'|'(\w+)' : no matching overloaded function found"
                                  r"|undefined function \"(\w+)\"")
_UNKNOWN_VARIABLE_RE = re.compile(r"`(\w+)' undeclared|'(\w+)' : undeclared identifier|undefined variable \"(\w+)\"")


def declared_names(source: str) -> tuple[set[str], set[str]]:
    """(variables, functions) a shader declares, as a reader (not a parser) finds them: a name after a
    type (``vec3 n``, ``uniform vec4 a, b``, a parameter), a struct's name and members, and a function's
    name before its ``(``."""
    text = strip_comments(source)
    structs = set(re.findall(r"\bstruct\s+(\w+)", text))
    types = _TYPES + "".join(f"|{re.escape(s)}" for s in structs)
    functions = set(re.findall(rf"\b(?:{types})\s+(\w+)\s*\(", text))
    variables: set[str] = set()
    for m in re.finditer(rf"\b(?:{types})\s+(?:\w+\s*(?:\[[^\]]*\])?\s*(?:=[^,;()]*)?,\s*)*\w+", text):
        declared = m.group(0)
        declared = re.sub(rf"^(?:{types})\s+", "", declared)
        for part in declared.split(","):
            name = re.match(r"\s*(\w+)", part)
            if name:
                variables.add(name.group(1))
    return variables - functions - structs, functions | structs


def _distance(a: str, b: str) -> int:
    """Optimal string alignment distance (Levenshtein with adjacent transpositions), case counting half:
    ``Normalize`` is nearer ``normalize`` than ``normalise`` is."""
    if a.lower() == b.lower():
        return 0
    prev2: list[int] = []
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a.lower(), 1):
        cur = [i] + [0] * len(b)
        for j, cb in enumerate(b.lower(), 1):
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb))
            if i > 1 and j > 1 and ca == b.lower()[j - 2] and a.lower()[i - 2] == cb:
                cur[j] = min(cur[j], prev2[j - 2] + 1)
        prev2, prev = prev, cur
    return prev[-1]


def nearest(name: str, candidates) -> list[str]:
    """The candidates within edit distance max(1, len(name) // 4) of ``name`` (at most 2, nearest first,
    a tie in name order); none for a name of fewer than 3 characters, where everything is near."""
    if len(name) < 3:
        return []
    limit = max(1, len(name) // 4)
    scored = sorted((_distance(name, c), c) for c in set(candidates) if c != name and abs(len(c) - len(name)) <= limit)
    scored = [(d, c) for d, c in scored if d <= limit]
    if not scored:
        return []
    best = scored[0][0]
    return [c for d, c in scored if d == best][:2]


def did_you_mean(message: str, source: str | None) -> str:
    """" (did you mean 'normalize'?)" for a message about an unknown function or variable, when one name
    of the GLSL built-ins or of the file's own declarations is within a small edit distance; else ""."""
    found = _UNKNOWN_FUNCTION_RE.search(message)
    variables, functions = declared_names(source or "")
    if found:
        name = next(g for g in found.groups() if g)
        pool = BUILTIN_FUNCTIONS | functions
    else:
        found = _UNKNOWN_VARIABLE_RE.search(message)
        if not found:
            return ""
        name = next(g for g in found.groups() if g)
        pool = BUILTIN_VARIABLES | variables
    near = nearest(name, pool)
    if not near:
        return ""
    return " (did you mean " + " or ".join(f"'{c}'" for c in near) + "?)"


def driver_messages(log: str, filename: str, line_offset: int = 0, source_lines: int | None = None,
                    source: str | None = None) -> list[Diagnostic]:
    """Map a driver's compile log onto the student's file; unknown formats are kept verbatim.

    ``source`` (the text the student wrote) lets a parser error name the line that lacks a ';'.
    """
    out: list[Diagnostic] = []
    for raw in log.splitlines():
        raw = raw.rstrip()
        if not raw.strip():
            continue
        m = _MESA_RE.match(raw)
        if m:
            line, col, sev, msg = int(m.group(2)), int(m.group(3)), m.group(4).lower(), m.group(5)
        elif (m := _NVIDIA_RE.match(raw)):
            line, col, sev, msg = int(m.group(2)), None, m.group(3).lower(), m.group(5)
        elif (m := _AMD_RE.match(raw)):
            line, col, sev, msg = int(m.group(3)), None, m.group(1).lower(), m.group(4)
        else:
            if out and out[-1].line is not None and raw.startswith((" ", "\t")):
                continue  # continuation of a located message
            out.append(Diagnostic(filename, None, "error", raw.strip()[:300]))
            continue
        line -= line_offset
        on_line: int | None = line
        if line < 1 or (source_lines and line > source_lines + 1):
            on_line = None
        severity = "warning" if sev == "warning" else "error"
        msg = msg.strip()[:300]
        related = None
        if on_line is not None and severity == "error":
            related = missing_semicolon_line(msg, on_line, source)
            if related is not None:
                msg += f" (is a ';' missing at the end of line {related}?)"
            msg += did_you_mean(msg, source)
        out.append(Diagnostic(filename, on_line, severity, msg, col,
                              None if related == on_line else related))
    return out


def link_messages(log: str) -> list[Diagnostic]:
    out = []
    for raw in log.splitlines():
        raw = raw.strip()
        if raw:
            raw = re.sub(r"^error:\s*", "", raw)
            out.append(Diagnostic("program", None, "error", f"link error: {raw[:300]}"))
    return out or [Diagnostic("program", None, "error", "the program did not link")]


# --------------------------------------------------------------------------- declarations

@dataclass(frozen=True)
class Declaration:
    """A global ``in``/``out``/``uniform`` variable as written in a shader (what the interface checks read)."""

    storage: str  # in | out | uniform | attribute | varying
    type: str  # as written: vec3, mat4, or a struct's name
    name: str
    line: int  # 1-based, in the student's file
    array: str | None = None  # the size as written ("8", "MAX_LIGHTS", ""), None when not an array


@dataclass(frozen=True)
class StructMember:
    struct: str
    type: str
    name: str
    line: int


_QUALIFIERS = {"flat", "smooth", "noperspective", "centroid", "sample", "invariant", "precise", "highp", "mediump",
               "lowp", "const", "patch"}
_STORAGE = {"in", "out", "uniform", "attribute", "varying"}
_TOKEN_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|\d+|\S")


def strip_comments(text: str) -> str:
    """Comments blanked to spaces, line breaks kept (so line numbers still hold)."""
    text = re.sub(r"/\*.*?\*/", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def _statements(text: str) -> list[list[tuple[str, int]]]:
    """Global-scope statements as [(token, line)] lists: function bodies skipped, preprocessor lines dropped."""
    text = strip_comments(text)
    lines = [("" if ln.lstrip().startswith("#") else ln) for ln in text.split("\n")]
    current: list[tuple[str, int]] = []
    out: list[list[tuple[str, int]]] = []
    depth, in_function = 0, False
    for lineno, line in enumerate(lines, 1):
        for tok in _TOKEN_RE.findall(line):
            if in_function:
                depth += tok == "{"
                depth -= tok == "}"
                if depth == 0:
                    in_function, current = False, []
                continue
            if tok == "{" and depth == 0 and any(t == "(" for t, _ in current):
                in_function, depth = True, 1
                continue
            current.append((tok, lineno))
            depth += tok == "{"
            depth -= tok == "}"
            if tok == ";" and depth == 0:
                out.append(current)
                current = []
    return out


def declarations(text: str) -> tuple[list[Declaration], list[StructMember]]:
    """The global in/out/uniform declarations of a shader and the members of its structs.

    A reader, not a parser: it understands what these exercises write (qualifiers,
    ``layout(...)``, several names per line, arrays, structs); interface blocks are
    reported by their instance name with type ``block``. Anything it cannot read is skipped.
    """
    decls, members = [], []
    for stmt in _statements(text):
        toks = [t for t, _ in stmt]
        if not toks:
            continue
        if toks[0] == "struct" and len(toks) > 2 and "{" in toks:
            struct = toks[1]
            body = stmt[toks.index("{") + 1:]
            i = 0
            while i < len(body):  # member declarations: type name[, name]... ;
                j = i
                while j < len(body) and body[j][0] != ";":
                    j += 1
                part = [(t, ln) for t, ln in body[i:j] if t not in _QUALIFIERS]
                if len(part) >= 2 and part[0][0] != "}":
                    mtype = part[0][0]
                    for k, (t, ln) in enumerate(part[1:], 1):
                        if re.match(r"[A-Za-z_]\w*$", t) and (k == 1 or part[k - 1][0] == ","):
                            members.append(StructMember(struct, mtype, t, ln))
                i = j + 1
            continue
        k = 0
        if toks[0] == "layout" and "(" in toks:
            depth = 0
            for k, t in enumerate(toks):
                depth += t == "("
                depth -= t == ")"
                if t == ")" and depth == 0:
                    break
            k += 1
        while k < len(toks) and toks[k] in _QUALIFIERS:
            k += 1
        if k >= len(toks) or toks[k] not in _STORAGE:
            continue
        storage = toks[k]
        k += 1
        while k < len(toks) and toks[k] in _QUALIFIERS:
            k += 1
        if k >= len(toks):
            continue
        if k + 1 < len(toks) and toks[k + 1] == "{":  # an interface block: Block { ... } instance;
            close = len(toks) - 1 - toks[::-1].index("}")
            if close + 1 < len(toks) and re.match(r"[A-Za-z_]\w*$", toks[close + 1]):
                decls.append(Declaration(storage, "block", toks[close + 1], stmt[close + 1][1]))
            continue
        vtype = toks[k]
        k += 1
        while k < len(stmt):
            t, ln = stmt[k]
            if not re.match(r"[A-Za-z_]\w*$", t):
                break
            array = None
            k += 1
            if k < len(toks) and toks[k] == "[":
                end = toks.index("]", k) if "]" in toks[k:] else len(toks)
                array = "".join(toks[k + 1:end])
                k = end + 1
            decls.append(Declaration(storage, vtype, t, ln, array))
            while k < len(toks) and toks[k] not in (",", ";"):  # an initialiser: skip to the next name
                k += 1
            if k >= len(toks) or toks[k] == ";":
                break
            k += 1
    return decls, members


def first_use(text: str, name: str) -> int | None:
    """The 1-based line where identifier ``name`` first appears outside a comment (a ``#define`` counts)."""
    pattern = re.compile(rf"\b{re.escape(name)}\b")
    for lineno, line in enumerate(strip_comments(text).split("\n"), 1):
        if pattern.search(line):
            return lineno
    return None


def uses(text: str, name: str) -> bool:
    """Whether ``name`` appears in a function body (a static use) of the shader."""
    text = strip_comments(text)
    depth, out = 0, []
    for ch in text:
        if ch == "{":
            depth += 1
        if depth:
            out.append(ch)
        if ch == "}":
            depth -= 1
    bodies = "".join(out)
    return re.search(rf"\b{re.escape(name)}\b", bodies) is not None
