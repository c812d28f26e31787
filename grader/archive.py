"""Safe extraction of a class's submissions archive (.zip, or .tar / .tar.gz / .tar.bz2 / .tar.xz).

An archive from a learning platform is untrusted input. Python's own ``extractall`` (before
3.12's filters) writes wherever a member's name points, follows links and trusts the sizes
in the headers. Here every member is checked before anything is written, and sizes are
counted while writing:

- names: no absolute path (``/x``, ``\\\\server``), no drive letter (``C:``), no ``..``
  component, no NUL, no backslash (a Windows separator that would become part of a name);
  two members with the same name are refused;
- kinds: regular files and folders only; symbolic links, hard links, devices and FIFOs are
  refused (a link could point at /etc or at another student's folder);
- limits (:class:`Limits`, documented in docs/batch-grading.md): total uncompressed size,
  number of members, size of one member and compression ratio (a zip bomb unpacks 1 MB into
  gigabytes: 42.zip is 42 KB for 4.5 PB). The sizes are enforced on the bytes actually
  written, not on the header's claim.

On any refusal nothing is left behind: the target folder is removed. Files are created with
``O_EXCL | O_NOFOLLOW`` inside a fresh folder, so no pre-existing link can redirect a write.
"""

from __future__ import annotations

import os
import re
import shutil
import stat
import tarfile
import zipfile
from dataclasses import dataclass
from pathlib import Path, PurePosixPath


@dataclass(frozen=True)
class Limits:
    """What an archive may unpack to. A class of 300 students with 4 assignments x 2 shaders of a
    few KB is about 2,400 files and a few MB; the defaults leave a wide margin above that."""

    max_total_bytes: int = 512 * 1024 * 1024
    max_member_bytes: int = 64 * 1024 * 1024
    max_members: int = 50_000
    max_ratio: float = 200.0  # uncompressed / compressed, per zip member and for the whole archive
    ratio_floor_bytes: int = 1024 * 1024  # ratios are only judged above this size (tiny files compress well)


class ArchiveError(Exception):
    """The archive is refused; the message names the archive and the member."""


_DRIVE = re.compile(r"^[A-Za-z]:")


def check_name(name: str) -> PurePosixPath:
    """The member name as a relative path inside the target, or ArchiveError."""
    if not name or "\x00" in name:
        raise ArchiveError("an empty name or a NUL character")
    if "\\" in name:
        raise ArchiveError("a backslash in the name (Windows paths are not accepted)")
    if name.startswith("/") or _DRIVE.match(name):
        raise ArchiveError("an absolute path")
    parts = [p for p in name.split("/") if p not in ("", ".")]
    if any(p == ".." for p in parts):
        raise ArchiveError("a '..' component (a path outside the target)")
    if not parts:
        raise ArchiveError("a name that is only '.' or '/'")
    return PurePosixPath(*parts)


def is_archive(path: Path) -> bool:
    name = Path(path).name.lower()
    return name.endswith((".zip", ".tar", ".tar.gz", ".tgz", ".tar.bz2", ".tar.xz"))


@dataclass
class _Member:
    name: str
    is_dir: bool
    size: int  # as declared
    compressed: int | None  # zip only
    open: object  # callable -> binary file object


def _zip_members(zf: zipfile.ZipFile):
    for info in zf.infolist():
        mode = (info.external_attr >> 16) & 0xFFFF
        kind = stat.S_IFMT(mode)
        if kind and kind not in (stat.S_IFREG, stat.S_IFDIR):
            what = "a symbolic link" if kind == stat.S_IFLNK else "not a regular file or folder"
            raise ArchiveError(f"{info.filename}: {what}")
        if info.flag_bits & 0x1:
            raise ArchiveError(f"{info.filename}: encrypted")
        yield _Member(info.filename, info.is_dir(), info.file_size, info.compress_size,
                      lambda info=info: zf.open(info))


def _tar_members(tf: tarfile.TarFile):
    for info in tf:
        if info.issym() or info.islnk():
            raise ArchiveError(f"{info.name}: a {'symbolic' if info.issym() else 'hard'} link")
        if not (info.isreg() or info.isdir()):
            raise ArchiveError(f"{info.name}: not a regular file or folder (a device or FIFO)")
        yield _Member(info.name, info.isdir(), info.size, None, lambda info=info: tf.extractfile(info))


class _TooLarge(Exception):
    pass


def _write_member(src, dest: Path, limit: int) -> int:
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0)
    fd = os.open(dest, flags, 0o644)
    written = 0
    with os.fdopen(fd, "wb") as out:
        while True:
            chunk = src.read(1 << 16)
            if not chunk:
                break
            written += len(chunk)
            if written > limit:  # the header's size may lie: count what is really written
                raise _TooLarge()
            out.write(chunk)
    return written


def extract(archive: Path, target: Path, limits: Limits = Limits()) -> Path:
    """Unpack ``archive`` into ``target`` (which must not exist yet) and return ``target``.

    Raises ArchiveError (with the archive's name) on any refusal, leaving no ``target`` behind.
    """
    archive, target = Path(archive), Path(target)
    if not archive.is_file():
        raise ArchiveError(f"{archive}: no such file")
    if target.exists() or target.is_symlink():
        raise ArchiveError(f"{target}: already exists")
    archive_bytes = archive.stat().st_size
    target.mkdir(parents=True)
    try:
        if zipfile.is_zipfile(archive):
            with zipfile.ZipFile(archive) as zf:
                _extract_members(_zip_members(zf), target, limits, archive_bytes)
        elif tarfile.is_tarfile(archive):
            with tarfile.open(archive) as tf:
                _extract_members(_tar_members(tf), target, limits, archive_bytes)
        else:
            raise ArchiveError("not a zip or tar archive")
    except ArchiveError as exc:
        shutil.rmtree(target, ignore_errors=True)
        raise ArchiveError(f"{archive.name}: refused: {exc}") from None
    except (zipfile.BadZipFile, tarfile.TarError, EOFError, OSError, NotImplementedError, RuntimeError) as exc:
        shutil.rmtree(target, ignore_errors=True)
        raise ArchiveError(f"{archive.name}: cannot be unpacked ({exc})") from None
    except BaseException:
        shutil.rmtree(target, ignore_errors=True)
        raise
    return target


def _extract_members(members, target: Path, limits: Limits, archive_bytes: int) -> None:
    seen: set[str] = set()
    total = count = 0
    for m in members:
        count += 1
        if count > limits.max_members:
            raise ArchiveError(f"more than {limits.max_members:,} members")
        try:
            rel = check_name(m.name)
        except ArchiveError as exc:
            raise ArchiveError(f"{m.name!r}: {exc}") from None
        key = rel.as_posix()
        if key in seen and not m.is_dir:
            raise ArchiveError(f"{m.name}: appears twice")
        seen.add(key)
        if m.size > limits.max_member_bytes:
            raise ArchiveError(f"{m.name}: declares {m.size:,} bytes; the limit is {limits.max_member_bytes:,}")
        if (m.compressed is not None and m.size > limits.ratio_floor_bytes
                and m.size > limits.max_ratio * max(m.compressed, 1)):
            raise ArchiveError(f"{m.name}: compression ratio over {limits.max_ratio:g} (a zip bomb?)")
        dest = target.joinpath(*rel.parts)
        # every parent must be a real folder we made: never write through a link
        parent = target
        for part in rel.parts[:-1] if not m.is_dir else rel.parts:
            parent = parent / part
            if parent.is_symlink() or (parent.exists() and not parent.is_dir()):
                raise ArchiveError(f"{m.name}: a path through a file")
            parent.mkdir(exist_ok=True)
        if m.is_dir:
            continue
        if total + m.size > limits.max_total_bytes:
            raise ArchiveError(f"unpacks to more than {limits.max_total_bytes:,} bytes in all")
        left = min(limits.max_member_bytes, limits.max_total_bytes - total)
        with m.open() as src:
            try:
                total += _write_member(src, dest, left)
            except FileExistsError:
                raise ArchiveError(f"{m.name}: appears twice") from None
            except _TooLarge:
                if left < limits.max_member_bytes:
                    raise ArchiveError(f"unpacks to more than {limits.max_total_bytes:,} bytes in all") from None
                raise ArchiveError(f"{m.name}: unpacks to more than {limits.max_member_bytes:,} bytes") from None
        if total > limits.ratio_floor_bytes and total > limits.max_ratio * max(archive_bytes, 1):
            raise ArchiveError(f"the archive unpacks to over {limits.max_ratio:g} times its size (a zip bomb?)")
        if total > limits.max_total_bytes:
            raise ArchiveError(f"unpacks to more than {limits.max_total_bytes:,} bytes")
