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

# Shaders for these exercises are 1-3 KB; 256 KiB is two orders of magnitude more and
# keeps a hostile multi-megabyte file away from the driver (docs/security.md).
MAX_SOURCE_BYTES = 256 * 1024
REQUIRED_VERSION = "#version 330 core"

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

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        tag = "" if self.severity == "error" else "warning: "
        return f"{where}: {tag}{self.message}"

    def to_json(self) -> dict:
        return {"file": self.file, "line": self.line, "column": self.column, "severity": self.severity,
                "message": self.message}


class SourceError(Exception):
    def __init__(self, diagnostics: list[Diagnostic]):
        super().__init__("; ".join(map(str, diagnostics)))
        self.diagnostics = diagnostics


def _blank_comments_non_ascii(text: str, filename: str) -> tuple[str, list[Diagnostic]]:
    """Replace non-ASCII characters inside comments with spaces; report those outside.

    GLSL's character set is ASCII; an accented name in a comment (or a Latin-1 byte that
    decoded as U+FFFD) must not fail an otherwise correct shader.
    """
    out, problems = [], []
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


def prepare_source(data: bytes, filename: str) -> tuple[str, list[Diagnostic]]:
    """Check a shader file's bytes; return driver-ready text and warnings, or raise SourceError."""
    if len(data) > MAX_SOURCE_BYTES:
        raise SourceError([Diagnostic(filename, None, "error",
                                      f"file is {len(data):,} bytes; the limit is {MAX_SOURCE_BYTES:,} bytes")])
    if not data.strip():
        raise SourceError([Diagnostic(filename, None, "error", "file is empty")])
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
    version_problem = _check_version(text, filename)
    if version_problem:
        raise SourceError([version_problem])
    return text, warnings


def _check_version(text: str, filename: str) -> Diagnostic | None:
    """The first directive must be ``#version 330`` (core): the handout's fixed interface.

    Comments may precede it (GLSL allows that); block comments are blanked line by line.
    """
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    for lineno, raw in enumerate(text.split("\n"), 1):
        stripped = re.sub(r"//.*", "", raw).strip()
        if not stripped:
            continue
        m = _VERSION_RE.match(stripped)
        if not m:
            return Diagnostic(filename, lineno, "error",
                              f"the shader must start with '{REQUIRED_VERSION}' (found {stripped[:40]!r})")
        version, profile = m.group(1), (m.group(2) or "core")
        if version != "330" or profile != "core":
            found = f"#version {version} {m.group(2) or ''}".strip()
            return Diagnostic(filename, lineno, "error",
                              f"unsupported '{found}': this course uses '{REQUIRED_VERSION}' "
                              "(it runs on every grading machine and on macOS)")
        return None
    return Diagnostic(filename, None, "error", "file holds only comments")


def _missing_semicolon_hint(message: str, line: int, source: str | None) -> str:
    """Parsers report a missing ';' on the line after it; point at the line that lacks it."""
    if not source or "expecting" not in message or "';'" not in message:
        return ""
    lines = source.split("\n")
    k = line - 2  # 0-based index of the line before
    while k >= 0 and not re.sub(r"//.*", "", lines[k]).strip():
        k -= 1
    if k >= 0:
        prev = re.sub(r"//.*", "", lines[k]).rstrip()
        if prev and not prev.endswith((";", "{", "}", ",", "(")) and not prev.lstrip().startswith("#"):
            return f" (is a ';' missing at the end of line {k + 1}?)"
    return ""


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
        if line < 1 or (source_lines and line > source_lines + 1):
            line = None
        severity = "warning" if sev == "warning" else "error"
        msg = msg.strip()[:300]
        if line is not None and severity == "error":
            msg += _missing_semicolon_hint(msg, line, source)
        out.append(Diagnostic(filename, line, severity, msg, col))
    return out


def link_messages(log: str) -> list[Diagnostic]:
    out = []
    for raw in log.splitlines():
        raw = raw.strip()
        if raw:
            raw = re.sub(r"^error:\s*", "", raw)
            out.append(Diagnostic("program", None, "error", f"link error: {raw[:300]}"))
    return out or [Diagnostic("program", None, "error", "the program did not link")]
