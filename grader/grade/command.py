"""The grade verb's work: list the class, skip what is unchanged, grade the rest in workers, write the gradebook.

Crash safety comes from the layout, not from bookkeeping: each student's result is one file
(DIR/<id>/result.json) written atomically (grader/atomic.py) after that student is graded,
and grades.csv is regenerated from those files (atomically) at the end of every run. A run
killed at any moment leaves each result either absent or complete, so a rerun grades the
absent ones and rewrites the gradebook: no row can be lost or doubled. Whether a stored
result is current is decided by ``content_hash``, a hash of the student's files, the
assignments' data and the options, stored in the result itself. The ids, the hashes, the CSV
and the shard manifest are grader/grade/gradebook.py's (``grader merge`` shares them); the run
itself is a :class:`ClassRun`.

The parent creates no GL context: each of the ``--jobs`` threads drives its own
:class:`grader.sandbox.Worker` (a spawn'd child), reused across students and recycled after
``DEFAULT_RECYCLE_AFTER`` jobs.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from ..archive import ArchiveError, extract, is_archive
from ..atomic import write_text
from ..result import Message, SubmissionResult
from ..jobs import warm
from ..runner import Options, grade_folder, new_result
from ..course.yamlcheck import SceneError
from ..submission import SubmissionError
from .gradebook import (GRADEBOOK, RESULT, SHARD_FILE, Student, content_hash, data_hash, gradebook, list_students,
                        max_points, read_result, shard_manifest, shard_of, status_counts, student_status)

if TYPE_CHECKING:
    from ..sandbox import Worker

EXIT_COMPLETE, EXIT_INCOMPLETE, EXIT_UNUSABLE = 0, 1, 2
UNPACKED = ".submissions"  # archives are unpacked here, one folder per archive content hash


class BatchError(Exception):
    """Nothing can be graded (exit status 2)."""


# --- the class folder -------------------------------------------------------------------------------------

def _unpack(archive: Path, out: Path, known) -> Path:
    """Unpack (once per archive content) into DIR/.submissions/<hash>/ and return the class folder in it."""
    digest = hashlib.sha256()
    with open(archive, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            digest.update(chunk)
    base = out / UNPACKED
    base.mkdir(parents=True, exist_ok=True)
    for stale in base.glob(".tmp-*"):  # a run killed while unpacking
        shutil.rmtree(stale, ignore_errors=True)
    final = base / digest.hexdigest()[:20]
    if not final.is_dir():
        tmp = base / f".tmp-{os.getpid()}"
        extract(archive, tmp)
        os.replace(tmp, final)
    for older in base.iterdir():  # an earlier download of the class: its results are kept, its files not
        if older != final and not older.name.startswith("."):
            shutil.rmtree(older, ignore_errors=True)
    return class_root(final, known)


def class_root(folder: Path, known) -> Path:
    """A zip of the class folder holds that folder (or __MACOSX beside it): descend into it, unless its
    own children are assignment folders (``known``: the course's names; then it is a class of one student)."""
    known = set(known)
    children = [c for c in folder.iterdir() if not c.name.startswith(".") and c.name != "__MACOSX"]
    if len(children) == 1 and children[0].is_dir() and not children[0].is_symlink():
        inner = children[0]
        if not any(c.name in known for c in inner.iterdir()):
            return inner
    return folder


# --- shards: a class graded on several machines (grader merge builds the one gradebook) -------------------

def parse_shard(text: str) -> tuple[int, int]:
    """'I/N' -> (I, N) with 1 <= I <= N (1-based, like a Slurm array 1-N; Kubernetes' 0-based
    JOB_COMPLETION_INDEX is I - 1)."""
    try:
        i, n = (int(x) for x in text.split("/"))
    except ValueError:
        raise BatchError(f"--shard {text!r}: give I/N, e.g. 2/3 (shard 2 of 3)") from None
    if not (n >= 1 and 1 <= i <= n):
        raise BatchError(f"--shard {text!r}: I must be between 1 and N (shards are numbered from 1)")
    return i, n


# --- progress ---------------------------------------------------------------------------------------------

def _duration(seconds: float) -> str:
    seconds = int(round(seconds))
    if seconds >= 3600:
        return f"{seconds // 3600}h{seconds % 3600 // 60:02d}m"
    return f"{seconds // 60}m{seconds % 60:02d}s" if seconds >= 60 else f"{seconds}s"


class Progress:
    """A bar with counts and ETA on a terminal; one plain line per student otherwise (logs, CI)."""

    def __init__(self, total: int, kept: int, stream=None):
        self.stream = stream or sys.stderr
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty() and os.environ.get("TERM") != "dumb"
        self.total, self.kept, self.done = total, kept, 0
        self.start = time.monotonic()
        self.lock = threading.Lock()

    def line(self, last: str = "") -> str:
        elapsed = time.monotonic() - self.start
        left = self.total - self.done
        eta = f"ETA {_duration(elapsed / self.done * left)}" if self.done else "ETA -"
        rate = f"{elapsed / self.done:.1f} s/student" if self.done else ""
        width = 24
        filled = int(width * self.done / self.total) if self.total else width
        bar = "#" * filled + "-" * (width - filled)
        kept = f", {self.kept} unchanged" if self.kept else ""
        return f"[{bar}] {self.done}/{self.total} graded{kept}  {rate}  {eta}  {last}".rstrip()

    def step(self, student: Student, status: str, seconds: float) -> None:
        with self.lock:
            self.done += 1
            if self.tty:
                text = self.line(f"{student.id[:30]}: {status}")
                self.stream.write("\r\033[K" + text[: shutil.get_terminal_size((100, 20)).columns - 1])
            else:
                self.stream.write(f"grade: {self.done}/{self.total} {student.id}: {status} ({seconds:.1f} s)\n")
            self.stream.flush()

    def finish(self) -> None:
        if self.tty and self.total:
            self.stream.write("\n")
            self.stream.flush()


# --- grading ----------------------------------------------------------------------------------------------

class _Abort(Exception):
    pass


def grade_one(student: Student, only: str | None, options: Options, worker) -> tuple[SubmissionResult | None, str]:
    """(result, problem): the result to store, or None with why the student could not be graded now."""
    try:
        graded = grade_folder(student.path, only, options, worker=worker)
    except SubmissionError as exc:
        result = new_result()
        result.errors = [Message.error(str(exc).replace(str(student.path), student.id))]
        return result, ""
    except RuntimeError as exc:  # the worker did not start: retry on the next run
        return None, str(exc)
    if graded.unavailable and graded.unavailable_kind == "worker":  # retry on the next run
        return None, graded.unavailable
    if graded.unavailable:
        raise _Abort(graded.unavailable)
    return graded.result, ""


def run(args) -> int:
    try:
        return _run(args)
    except BatchError as exc:
        print(f"grader: {exc}", file=sys.stderr)
        return EXIT_UNUSABLE


def _lock(out: Path):
    """One run per --out at a time: two would grade the same students twice (harmless, but slow)."""
    import fcntl

    f = open(out / ".lock", "w")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        f.close()
        raise BatchError(f"{out}: another 'grader grade' is writing there") from None
    return f


def _run(args) -> int:
    options = Options(args.course)
    if args.timeout:
        options.timeout = args.timeout
    jobs = max(1, int(args.jobs or 1))
    known = options.course.names()
    if args.assignment and args.assignment not in known:
        raise BatchError(f"unknown assignment {args.assignment!r} (one of: {', '.join(known)})")
    columns = [args.assignment] if args.assignment else known
    try:
        for name in columns:  # a broken YAML stops the batch before anything is graded
            options.course.load(name)
    except SceneError as exc:
        raise BatchError(str(exc)) from None
    source, out = Path(args.submissions), Path(args.out)
    if not source.exists():
        raise BatchError(f"{source}: no such folder or archive")
    if out.exists() and not out.is_dir():
        raise BatchError(f"{out}: exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    lock = _lock(out)
    try:
        if source.is_file():
            if not is_archive(source):
                raise BatchError(f"{source}: not a folder or a .zip / .tar.gz archive")
            try:
                root = _unpack(source, out, known)
            except ArchiveError as exc:
                raise BatchError(str(exc)) from None
        elif source.is_dir():
            root = source
        else:
            raise BatchError(f"{source}: not a folder or an archive")
        shard = parse_shard(args.shard) if getattr(args, "shard", None) else None
        return ClassRun(root, out, args.assignment, columns, options, jobs, args.force, shard).run()
    finally:
        lock.close()


def _remove_leftovers(out: Path) -> None:
    """Temporary files of a run killed while writing (atomic.write_bytes' .NAME.*.tmp): never a result."""
    for tmp in [*out.glob(".*.tmp"), *out.glob(f"*/.{RESULT}.*.tmp")]:
        try:
            tmp.unlink()
        except OSError:
            pass


@dataclass
class ClassRun:
    """One ``grader grade`` run over a class folder: what it was given, then its state as the steps of
    :meth:`run` fill it in. The pool's threads share ``results``, ``problems`` and ``workers`` under
    ``lock``; ``abort`` keeps the students not started yet from starting (the grading machine cannot
    grade, Ctrl-C)."""

    root: Path  # the class folder (an archive's, unpacked)
    out: Path
    only: str | None  # --assignment
    columns: list[str]  # the gradebook's assignment columns
    options: Options
    jobs: int
    force: bool = False
    shard: tuple[int, int] | None = None  # (I, N) of --shard I/N

    started: float = field(default_factory=time.monotonic)
    everyone: list[Student] = field(default_factory=list)  # the whole class: names under --out are decided on it
    students: list[Student] = field(default_factory=list)  # this run's: its shard's, or everyone
    shared: str = ""  # data_hash: the course data and options, part of every student's content_hash
    results: dict[str, SubmissionResult] = field(default_factory=dict)  # safe id -> kept or graded result
    todo: list[Student] = field(default_factory=list)  # the students with no current result
    problems: dict[str, str] = field(default_factory=dict)  # id -> why not graded now (retried on the next run)
    stopped: list[str] = field(default_factory=list)  # why the run stopped early: the grading machine, Ctrl-C
    interrupted: bool = False  # Ctrl-C
    abort: threading.Event = field(default_factory=threading.Event)
    lock: threading.Lock = field(default_factory=threading.Lock)
    local: threading.local = field(default_factory=threading.local)  # one isolated worker per pool thread
    workers: list[Worker] = field(default_factory=list)  # every one started, closed at the end
    progress: Progress | None = None

    def run(self) -> int:
        """List the class, keep what is current, grade the rest, write the gradebook: the exit status."""
        _remove_leftovers(self.out)
        self.list_class()
        self.keep_current()
        self.grade_todo()
        self.write_gradebook()
        return self.finish()

    def list_class(self) -> None:
        self.everyone = list_students(self.root, self.out)  # names under --out: on the whole class, shard or not
        self.students = [st for st in self.everyone
                         if self.shard is None or shard_of(st.raw, self.shard[1]) == self.shard[0]]
        # one student's submission given as the class: its folders are the assignments, each then "unusable"
        named = sorted({st.raw for st in self.everyone} & set(self.options.course.names()))
        if len(named) >= 2 and 2 * len(named) >= len(self.everyone):
            shown = ", ".join(named[:3]) + (", ..." if len(named) > 3 else "")
            print(f"grader: note: {len(named)} of the {len(self.everyone)} student folders are named after this "
                  f"course's assignments ({shown}): grader grade takes a folder holding one folder per student; "
                  f"one student's submission is graded by 'grader check'", file=sys.stderr)

    def keep_current(self) -> None:
        """Each student's stored result is kept when its content_hash is current; the others are to do."""
        self.shared = data_hash(self.options, self.columns, self.only)
        for st in self.students:
            st.content_hash = content_hash(self.shared, st)
            stored = None if self.force else read_result(self.out, st)
            if stored is not None and stored.content_hash == st.content_hash and stored.student == st.id:
                self.results[st.safe] = stored
            else:
                self.todo.append(st)
        self.progress = Progress(len(self.todo), len(self.students) - len(self.todo))

    def worker(self) -> Worker:
        """This pool thread's worker, kept for its students (started on its first)."""
        from ..sandbox import Worker, render_threads_for

        if not hasattr(self.local, "worker"):
            # a fresh (or recycled) worker is warmed before its first student: meshes, references, hints
            self.local.worker = Worker(render_threads=render_threads_for(self.jobs), warm_up=(
                warm, {"course": self.options.course, "assignments": self.columns}))
            with self.lock:
                self.workers.append(self.local.worker)
        return self.local.worker

    def grade_student(self, st: Student) -> None:
        """Grade one student in this thread's worker and store the result at once (a pool task)."""
        if self.abort.is_set():
            return
        t0 = time.monotonic()
        try:
            # a scene that overran its time limit is retried inside (grader/pacing.py)
            result, problem = grade_one(st, self.only, self.options, self.worker())
        except _Abort as exc:
            self.stopped.append(str(exc))
            self.abort.set()
            return
        except Exception as exc:  # a grader bug must not stop the class: record, retry next run
            result, problem = None, f"internal grader error: {type(exc).__name__}: {exc}"
        if result is not None:
            result.student, result.content_hash = st.id, st.content_hash
            write_text(self.out / st.safe / RESULT, json.dumps(result.to_json(), indent=2) + "\n")
        with self.lock:
            if result is not None:
                self.results[st.safe] = result
            else:
                self.problems[st.id] = problem
        assert self.progress is not None  # keep_current made it
        self.progress.step(st, student_status(result).value, time.monotonic() - t0)

    def grade_todo(self) -> None:
        """The students to do, in --jobs threads; Ctrl-C stops the run and keeps the results so far."""
        pool = ThreadPoolExecutor(max_workers=max(1, min(self.jobs, len(self.todo))), thread_name_prefix="grade")
        try:
            futures = [pool.submit(self.grade_student, st) for st in self.todo]
            for future in futures:
                while not future.done():  # a short wait keeps Ctrl-C responsive
                    wait([future], timeout=0.2)
        except KeyboardInterrupt:  # workers die with us (PR_SET_PDEATHSIG); results so far are kept
            self.interrupted = True
            self.abort.set()
            self.stopped.append("interrupted")
        finally:
            pool.shutdown(wait=not self.interrupted, cancel_futures=True)
            for w in self.workers:
                w.close()
        if self.progress is not None:
            self.progress.finish()

    def write_gradebook(self) -> None:
        maxima = max_points(self.options.course, self.columns)
        write_text(self.out / GRADEBOOK, gradebook(self.students, self.results, self.columns, maxima))
        if self.shard is not None:
            write_text(self.out / SHARD_FILE, shard_manifest(self.shard, self.everyone, self.students, self.results,
                                                             self.columns, maxima, self.shared, self.only))

    def finish(self) -> int:
        """What the run says at its end, and its exit status."""
        if self.interrupted:
            print(f"interrupted: {len(self.results)} of {len(self.students)} results kept; run the same command "
                  f"again to finish", file=sys.stderr)
            return 130
        if self.stopped:
            print(f"grader: {self.stopped[0]}", file=sys.stderr)
            return EXIT_UNUSABLE
        print(summary(self.students, self.results, len(self.todo), time.monotonic() - self.started, self.jobs))
        for sid, problem in sorted(self.problems.items()):
            print(f"  not graded: {sid}: {problem} (run again to retry)")
        print(f"gradebook: {self.out / GRADEBOOK}")
        return EXIT_INCOMPLETE if self.problems else EXIT_COMPLETE


def summary(students: list[Student], results: dict[str, SubmissionResult], graded: int, seconds: float,
            jobs: int) -> str:
    kept = len(students) - graded
    rate = f", {seconds / graded:.2f} s per student with --jobs {jobs}" if graded else ""
    return (f"{len(students)} students: {status_counts(students, results)}\n"
            f"graded {graded}, kept {kept} unchanged, in {seconds:.1f} s{rate}")
