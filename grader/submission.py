"""The edge where a student's files come in: find the assignments in a folder, read shaders safely.

Rules (docs/security.md): a submission is read, never executed; symbolic links are never
followed (a link is refused, so ``shader.frag -> /etc/shadow`` leaks nothing); only regular
files are opened, without blocking (a FIFO cannot hang the grader); at most
``MAX_SOURCE_BYTES`` + 1 bytes are read, so a 6 MB file is refused without being loaded.
"""

from __future__ import annotations

import os
import stat
from dataclasses import dataclass
from pathlib import Path

from .glsl import MAX_SOURCE_BYTES
from .grading import Sources

SHADER_FILES = ("shader.vert", "shader.frag")


class SubmissionError(Exception):
    """PATH itself is unusable (exit status 2)."""


@dataclass
class Entry:
    assignment: str
    folder: Path  # where shader.vert and shader.frag are looked for
    label: str  # how messages name the folder, relative to the submission


def _is_real_dir(path: Path) -> bool:
    try:
        return stat.S_ISDIR(os.lstat(path).st_mode)
    except OSError:
        return False


def locate(path: Path, known: list[str], only: str | None = None) -> list[Entry]:
    """The assignments a submission folder holds, in the order of ``known``.

    With ``only``, PATH may hold the shaders itself or an ``only/`` subfolder. Without it,
    assignment folders absent from PATH are skipped; none at all is a SubmissionError.
    """
    path = Path(path)
    if not path.exists():
        raise SubmissionError(f"{path}: no such folder")
    if os.path.islink(path) or not path.is_dir():
        raise SubmissionError(f"{path}: not a folder (give the folder that holds your assignment folders)")
    if only is not None:
        if only not in known:
            raise SubmissionError(f"unknown assignment {only!r} (one of: {', '.join(known)})")
        sub = path / only
        if _is_real_dir(sub):
            return [Entry(only, sub, f"{only}/")]
        return [Entry(only, path, "")]
    entries = [Entry(name, path / name, f"{name}/") for name in known if _is_real_dir(path / name)]
    if not entries:
        flat = [f for f in SHADER_FILES if (path / f).exists()]
        hint = (" It holds shader files directly: add --assignment NAME." if flat else "")
        raise SubmissionError(f"{path}: no assignment folders found (expected one or more of "
                              f"{', '.join(n + '/' for n in known)}).{hint}")
    return entries


def read_shader(folder: Path, name: str, label: str) -> tuple[bytes | None, str | None]:
    """(bytes, None) or (None, problem) for one shader file; never follows a link."""
    path = folder / name
    shown = f"{label}{name}"
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return None, f"{shown}: missing (expected {name} in {label or 'the folder'})"
    except OSError as exc:
        return None, f"{shown}: cannot be read ({exc.strerror})"
    if stat.S_ISLNK(st.st_mode):
        return None, f"{shown}: is a symbolic link; submit the file itself (links are never followed)"
    if not stat.S_ISREG(st.st_mode):
        return None, f"{shown}: is not a regular file"
    if st.st_size > MAX_SOURCE_BYTES:
        return None, f"{shown}: file is {st.st_size:,} bytes; the limit is {MAX_SOURCE_BYTES:,} bytes"
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        return None, f"{shown}: cannot be read ({exc.strerror})"
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):  # swapped between lstat and open
            return None, f"{shown}: is not a regular file"
        chunks, size = [], 0
        while size <= MAX_SOURCE_BYTES:
            chunk = os.read(fd, 65536)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    finally:
        os.close(fd)
    if size > MAX_SOURCE_BYTES:
        return None, f"{shown}: file is over the limit of {MAX_SOURCE_BYTES:,} bytes"
    return b"".join(chunks), None


def read_sources(entry: Entry) -> Sources:
    if os.path.islink(entry.folder):
        return Sources(None, None, problems=[f"{entry.label}: is a symbolic link; submit the folder itself"])
    (vert, p1), (frag, p2) = (read_shader(entry.folder, name, entry.label) for name in SHADER_FILES)
    vert_name, frag_name = (f"{entry.label}{name}" for name in SHADER_FILES)
    return Sources(vert, frag, vert_name, frag_name, [p for p in (p1, p2) if p])
