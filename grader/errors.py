"""What goes wrong, told the way its reader needs it: never as a traceback.

A :class:`ReportedError` is a problem in someone's own files (a course's YAML, a reference
solution, a submission): its message says what and where, and is shown as is. Any other
exception is the grader's own fault: the user reads one line that says so, and the traceback
goes to a log file that line names, for whoever maintains the grader.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path


class ReportedError(Exception):
    """An error whose message is the whole story (file:line where it has one): shown without a traceback."""


def log_dir() -> Path:
    """Where internal errors are logged: ``$XDG_STATE_HOME/shader-grader/errors`` (the XDG base directory
    for logs; default ``~/.local/state``)."""
    base = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(base) / "shader-grader" / "errors"


def write_log(details: str, what: str = "") -> Path | None:
    """Keep ``details`` (a traceback) in a new log file (:func:`log_dir`, else the temporary folder);
    its path, or None when none can be written (the one line then says so)."""
    fd = name = None
    for folder in (log_dir(), Path(tempfile.gettempdir())):
        try:
            folder.mkdir(parents=True, exist_ok=True)
            fd, name = tempfile.mkstemp(prefix=time.strftime("grader-%Y%m%d-%H%M%S-"), suffix=".log", dir=folder)
            break
        except OSError:
            continue
    if fd is None or name is None:
        return None
    with os.fdopen(fd, "w", encoding="utf-8", errors="replace") as f:
        f.write(f"grader internal error, {time.strftime('%Y-%m-%d %H:%M:%S')}, pid {os.getpid()}\n")
        f.write(f"command: {' '.join(sys.argv)}\n")
        if what:
            f.write(f"while: {what}\n")
        f.write("\n" + details.rstrip() + "\n")
    return Path(name)


def internal_error_line(summary: str, log: Path | None) -> str:
    """The one line a user reads for the grader's own failure."""
    where = f"the details are in {log}" if log else "no log file could be written"
    return (f"grader: internal error ({summary}): this is the grader's fault, not your files'; {where} "
            f"(send it to whoever maintains the grader)")


def report_internal_error(what: str) -> None:
    """Inside ``except``: log the exception being handled and print the one line for it on stderr."""
    import traceback

    exc = sys.exc_info()[1]
    summary = f"{type(exc).__name__}: {exc}".splitlines()[0][:300] if exc is not None else "unknown"
    print(internal_error_line(f"{what}: {summary}", write_log(traceback.format_exc(), what)), file=sys.stderr)


def job_failure_line(result, what: str) -> str:
    """The one line for a worker job (grader.sandbox.JobResult) that did not return: a reported error's
    own message; the grader's own error with its traceback logged; a crash or a timeout in words."""
    if result.status == "error" and result.reported:
        return f"grader: {result.detail}"
    if result.status == "error":
        return internal_error_line(f"{what}: {result.detail.splitlines()[0] if result.detail else 'no detail'}",
                                   write_log(result.traceback or result.detail, what))
    return f"grader: {what} failed: {result.status.replace('_', ' ')} ({result.detail})"


class PipeSafeStream:
    """A text stream whose reader may go away (``grader check | head -3``).

    The first broken pipe points the stream's file descriptor at /dev/null, and every later
    write goes nowhere: the verb finishes its work (its files, its exit status) and Python's
    flush at exit meets no broken pipe either.
    """

    def __init__(self, stream):
        self._stream = stream
        self.broken = False

    def write(self, text: str) -> int:
        if not self.broken:
            try:
                return self._stream.write(text)
            except BrokenPipeError:
                self._silence()
        return len(text)

    def flush(self) -> None:
        if not self.broken:
            try:
                self._stream.flush()
            except BrokenPipeError:
                self._silence()

    def _silence(self) -> None:
        self.broken = True
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())
            os.close(devnull)
        except (OSError, ValueError, AttributeError):
            pass  # not a file descriptor (a test's capture): dropping the writes is enough

    def __getattr__(self, name):
        return getattr(self._stream, name)
