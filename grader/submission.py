"""The edge where a student's files come in: find the assignments in a folder, read shaders safely.

Rules (docs/security.md): a submission is read, never executed; symbolic links are never
followed (a link is refused, so ``shader.frag -> /etc/shadow`` leaks nothing); only regular
files are opened, without blocking (a FIFO cannot hang the grader); at most
``MAX_SOURCE_BYTES`` + 1 bytes are read, so a 6 MB file is refused without being loaded.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .course.model import DEFAULT_FILES
from .glsl import MAX_SOURCE_BYTES
from .grading import Sources

SHADER_FILES = DEFAULT_FILES  # an assignment's (vertex, fragment) file names where its YAML has no files:
# what a file of GLSL is called besides an assignment's own names: a folder holding one is a shader folder,
# and a student whose files are named otherwise is told the names the assignment needs
GLSL_SUFFIXES = (".vert", ".frag", ".vs", ".fs", ".vsh", ".fsh", ".glsl", ".vertex", ".fragment")

FilesOf = Callable[[str], tuple]  # assignment name -> its (vertex, fragment) file names (Course.shader_files)


class SubmissionError(Exception):
    """PATH itself is unusable (exit status 2)."""


@dataclass
class Entry:
    assignment: str
    folder: Path  # where the assignment's two shader files are looked for
    label: str  # how messages name the folder, relative to the submission
    files: tuple = SHADER_FILES  # (vertex, fragment): the assignment's file names


def needs(files: tuple) -> str:
    """An assignment's two files, as messages name them: "phong.vert and phong.frag"."""
    return f"{files[0]} and {files[1]}"


def _is_real_dir(path: Path) -> bool:
    try:
        return stat.S_ISDIR(os.lstat(path).st_mode)
    except OSError:
        return False


IGNORED = ("__MACOSX",)  # what a zip made on macOS carries beside the real folder


def _listing(path: Path) -> list[str]:
    """The visible entries of a folder, folders with a trailing '/', sorted (for messages)."""
    try:
        names = sorted(n for n in os.listdir(path) if not n.startswith(".") and n not in IGNORED)
    except OSError:
        return []
    return [f"{n}/" if _is_real_dir(path / n) else n for n in names]


def _found(path: Path, limit: int = 12) -> str:
    names = _listing(path)
    if not names:
        return "it is empty"
    more = f" and {len(names) - limit} more" if len(names) > limit else ""
    return "it holds " + ", ".join(names[:limit]) + more


def _shaders(path: Path, names) -> list[str]:
    """The entries of a folder that are shader files: those of ``names`` (in their order), then any other whose
    name a GLSL file has (sorted)."""
    try:
        listed = sorted(n for n in os.listdir(path) if not n.startswith(".") and n not in IGNORED)
    except OSError:
        return []
    own = [n for n in names if n in listed]
    return own + [n for n in listed if n not in own and n.lower().endswith(GLSL_SUFFIXES) and not _is_real_dir(path / n)]


def _has_shaders(path: Path, names=SHADER_FILES) -> bool:
    return bool(_shaders(path, names))


def _wrapper(path: Path, known: list[str], only: str | None, others=()) -> Path | None:
    """The one folder a zip of 'my-shaders/' wraps everything in, when nothing else is at the top
    (never a folder named after an assignment: that one is the submission's own, or another's)."""
    entries = _listing(path)
    if len(entries) != 1 or not entries[0].endswith("/"):
        return None
    inner = path / entries[0][:-1]
    if inner.name in known or inner.name == only or inner.name in others:
        return None
    return inner


def _layout(known: list[str], files_of: FilesOf) -> str:
    """The folders a course's submission holds, each with its two files: "phong/, cel/, each with shader.vert
    and shader.frag", or, where the assignments name their files differently, each folder's own."""
    named = {n: tuple(files_of(n)) for n in known}
    if len(set(named.values())) == 1:
        return f"{', '.join(f'{n}/' for n in known)}, each with {needs(next(iter(named.values())))}"
    return ", ".join(f"{n}/ with {needs(f)}" for n, f in named.items())


def _assignment_flag(path: Path, known: list[str]) -> str:
    """The other way out for a folder of one assignment's shaders checked on its own: name the assignment
    (every verb that finds a submission's folders takes --assignment)."""
    try:
        name = path.resolve().name
    except OSError:
        name = path.name
    if name in known:
        return f"; or, to check this folder as the {name} assignment, add --assignment {name}"
    return "; or, to check these files as one assignment, add --assignment NAME with its name"


def locate(path: Path, known: list[str], only: str | None = None, others=(),
           files: FilesOf | None = None) -> list[Entry]:
    """The assignments a submission folder holds, in the order of ``known``.

    With ``only``, PATH may hold the shaders itself or an ``only/`` subfolder. Without it,
    assignment folders absent from PATH are left to the caller (graded as not submitted); none
    at all is a SubmissionError whose message lists what was found and what was expected, in
    the student's terms (paths relative to the submission). One wrapping folder (a zip of
    ``my-shaders/``) is looked through; a bundle that grades a single assignment takes the two
    files at the top as that assignment. ``others``: the course's assignments this grader does not
    grade (a one-assignment bundle), so a folder of another lab is named as such. ``files``: each
    assignment's (vertex, fragment) file names (the course's ``Course.shader_files``; shader.vert and
    shader.frag where None), asked only of the assignments looked for.
    """
    path = Path(path)
    files_of: FilesOf = files or (lambda name: SHADER_FILES)
    if not path.exists():
        raise SubmissionError(f"{path}: no such folder")
    if os.path.islink(path) or not path.is_dir():
        raise SubmissionError(f"{path}: not a folder (give the folder that holds your assignment folders)")
    if only is not None and only not in known:
        raise SubmissionError(f"unknown assignment {only!r} (one of: {', '.join(known)})")
    if only is None and len(known) == 1:
        only = known[0]
    names = list(files_of(only) if only is not None else dict.fromkeys(f for n in known for f in files_of(n)))
    inner = _wrapper(path, known, only, others)
    if inner is not None and (_has_shaders(inner, names) or any(_is_real_dir(inner / n) for n in known)):
        prefix = f"{inner.name}/"
        return [Entry(e.assignment, e.folder, prefix + e.label, e.files)
                for e in locate(inner, known, only, others, files_of)]
    if only is not None:
        own = tuple(files_of(only))
        sub = path / only
        if _is_real_dir(sub):
            return [Entry(only, sub, f"{only}/", own)]
        if not _has_shaders(path, names):
            others = [n[:-1] for n in _listing(path) if n.endswith("/") and _has_shaders(path / n[:-1], names)]
            if others:
                raise SubmissionError(
                    f"this is the {only} assignment, but your submission holds shaders only in "
                    f"{', '.join(o + '/' for o in others)} (another assignment's folder?): upload {only}'s "
                    f"{needs(own)}, at the top or in a folder named {only}/")
        return [Entry(only, path, "", own)]
    entries = [Entry(name, path / name, f"{name}/", tuple(files_of(name))) for name in known
               if _is_real_dir(path / name)]
    if not entries:
        top = _shaders(path, names)
        if top:
            named = {tuple(files_of(n)) for n in known}
            what, where = (needs(next(iter(named))), ", ".join(f"{n}/" for n in known)) if len(named) == 1 else \
                ("shaders", _layout(known, files_of))
            raise SubmissionError(
                f"your submission holds {', '.join(top)} at its top, but this grader grades {len(known)} "
                f"assignments: put each assignment's {what} in a folder named after it ({where})"
                + _assignment_flag(path, known))
        raise SubmissionError(f"no assignment folders found in your submission ({_found(path)}); expected one or "
                              f"more of {_layout(known, files_of)}")
    return entries


def read_shader(folder: Path, name: str, label: str) -> tuple[bytes | None, str | None]:
    """(bytes, None) or (None, problem) for one shader file; never follows a link."""
    path = folder / name
    shown = f"{label}{name}"
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        where = label or "your submission"
        return None, f"{shown}: missing (expected {name} in {where}; {_found(folder)})"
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
    files = tuple(entry.files)
    vert_name, frag_name = (f"{entry.label}{name}" for name in files)
    if os.path.islink(entry.folder):
        return Sources(None, None, vert_name, frag_name,
                       problems=[f"{entry.label}: is a symbolic link; submit the folder itself"])
    if not any(os.path.lexists(entry.folder / name) for name in files):  # said once, not per file
        where = entry.label or "your submission"
        problem = f"{where}: {needs(files)} are missing ({_found(entry.folder)})"
        if _has_shaders(entry.folder, files):  # shaders, named otherwise: the names it needs
            problem += (f"; this assignment's shaders are named {files[0]} (the vertex shader) and {files[1]} "
                        f"(the fragment shader): rename yours")
        return Sources(None, None, vert_name, frag_name, problems=[problem])
    (vert, p1), (frag, p2) = (read_shader(entry.folder, name, entry.label) for name in files)
    return Sources(vert, frag, vert_name, frag_name, [p for p in (p1, p2) if p])
