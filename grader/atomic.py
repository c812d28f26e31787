"""Atomic file writes: a reader (or a rerun after kill -9) sees the old file or the new one, never half."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_FILE_MODE = 0o666 & ~_umask()  # what open() would give; mkstemp's 0600 would hide reports from a web server


def write_bytes(path: Path, data: bytes, durable: bool = True) -> None:
    """``data`` to ``path`` through a temporary file renamed over it. ``durable``: fsync'd before the rename,
    so it survives a power loss as well; without, a reader still sees the old file or the new one whole (the
    rename), at about 2-3 ms less a file (grader watch's report, rewritten on every save)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, _FILE_MODE)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            if durable:
                os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_text(path: Path, text: str, durable: bool = True) -> None:
    write_bytes(path, text.encode("utf-8"), durable)


def write_json(document, target: str) -> None:
    """A command's --json FILE: indented JSON, written atomically; '-' is standard output."""
    import json
    import sys

    text = json.dumps(document, indent=2) + "\n"
    if target == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
    else:
        write_text(Path(target), text)
