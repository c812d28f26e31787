"""The grade verb's work: list the class, skip what is unchanged, grade the rest in workers, write the gradebook.

Crash safety comes from the layout, not from bookkeeping: each student's result is one file
(DIR/<id>/result.json) written atomically (grader/atomic.py) after that student is graded,
and grades.csv is regenerated from those files (atomically) at the end of every run. A run
killed at any moment leaves each result either absent or complete, so a rerun grades the
absent ones and rewrites the gradebook: no row can be lost or doubled. Whether a stored
result is current is decided by ``content_hash``, a hash of the student's files, the
assignments' data and the options, stored in the result itself.

The parent creates no GL context: each of the ``--jobs`` threads drives its own
:class:`grader.sandbox.Worker` (a spawn'd child), reused across students and recycled after
``DEFAULT_RECYCLE_AFTER`` jobs.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import re
import shutil
import stat
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path

from .. import __version__
from ..archive import ArchiveError, extract, is_archive
from ..atomic import write_text
from ..result import Message, Status, SubmissionResult, Ungraded
from ..runner import Options, grade_folder, new_result
from ..scene import SceneError, assignment_names, load_assignment
from ..submission import SubmissionError

EXIT_COMPLETE, EXIT_INCOMPLETE, EXIT_UNUSABLE = 0, 1, 2
RESULT = "result.json"
GRADEBOOK = "grades.csv"
UNPACKED = ".submissions"  # archives are unpacked here, one folder per archive content hash
# files larger than this are hashed by their size alone: the grader refuses any source over
# glsl.MAX_SOURCE_BYTES (256 KiB) by its size, so their bytes decide nothing (and a clock never decides identity)
HASH_FILE_LIMIT = 1 << 20
HASH_ENTRY_LIMIT = 5000  # entries per student folder that take part in the hash
# the class summary's order (grader grade's closing lines, grader merge's), and the counts it always shows
SUMMARY_ORDER: tuple[Status | Ungraded, ...] = (
    Status.PASSED, Status.FAILED, Status.COMPILE_ERROR, Status.CRASHED, Status.TIMED_OUT, Status.MISSING,
    Status.ERROR, Status.NOT_SUBMITTED, Ungraded.UNUSABLE, Ungraded.NOT_GRADED)
ALWAYS_COUNTED = (Status.PASSED, Status.FAILED, Status.COMPILE_ERROR, Status.CRASHED, Status.TIMED_OUT)


class BatchError(Exception):
    """Nothing can be graded (exit status 2)."""


# --- naming and hashing -----------------------------------------------------------------------------------

_UNSAFE = re.compile(r"[^A-Za-z0-9._@+-]")


def display_id(raw: str) -> str:
    """The folder name as text (an undecodable byte becomes U+FFFD)."""
    return raw.encode("utf-8", "surrogateescape").decode("utf-8", "replace")


def safe_id(raw: str) -> str:
    """A file name for a student id: [A-Za-z0-9._@+-] only, no leading dot or dash, at most 100 characters.
    An id that had to change gets a short hash of the original, so two ids never share a folder."""
    safe = _UNSAFE.sub("_", raw).lstrip(".-")[:100]
    if safe != raw or not safe:
        digest = hashlib.sha256(raw.encode("utf-8", "surrogateescape")).hexdigest()[:8]
        safe = f"{safe or 'student'}-{digest}"
    return safe


def _hash_file(h, path: Path, st: os.stat_result) -> None:
    if st.st_size > HASH_FILE_LIMIT:
        h.update(f"big:{st.st_size}".encode())
        return
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        h.update(f"unreadable:{exc.errno}".encode())
        return
    with os.fdopen(fd, "rb") as f:
        h.update(f.read(HASH_FILE_LIMIT + 1))


def student_hash(path: Path) -> str:
    """A hash of what a student submitted: names, kinds and contents, never following a link."""
    h = hashlib.sha256()
    entries = 0

    def visit(p: Path, rel: str) -> None:
        nonlocal entries
        entries += 1
        if entries > HASH_ENTRY_LIMIT:
            return
        try:
            st = os.lstat(p)
        except OSError as exc:
            h.update(f"{rel}\0gone:{exc.errno}\0".encode("utf-8", "surrogateescape"))
            return
        kind = stat.S_IFMT(st.st_mode)
        h.update(f"{rel}\0{kind}\0".encode("utf-8", "surrogateescape"))
        if stat.S_ISLNK(st.st_mode):
            h.update(os.readlink(p).encode("utf-8", "surrogateescape"))
        elif stat.S_ISREG(st.st_mode):
            _hash_file(h, p, st)
        elif stat.S_ISDIR(st.st_mode):
            try:
                names = sorted(os.listdir(p))
            except OSError:
                names = []
            for name in names:
                visit(p / name, f"{rel}/{name}")
        h.update(b"\1")

    visit(path, ".")
    return h.hexdigest()


def data_hash(options: Options, columns: list[str], only: str | None) -> str:
    """What else decides a grade: each graded assignment's course data (grader.cache.assignment_digest:
    the grader's version and code, the YAML, the renders and their references, the hint store, the
    one definition the document cache uses too) and the options (time limits, --assignment)."""
    from ..cache import assignment_digest
    from ..diagnosis import MistakeStore
    from ..refstore import ReferenceStore

    store = ReferenceStore(Path(options.images_dir), Path(options.solutions_dir))
    mistakes = MistakeStore()
    digest = mistakes.digest if mistakes.manifest else ""
    h = hashlib.sha256(f"{options.timeout!r}\0{options.scene_floor_s!r}\0{options.scene_factor!r}\0"
                       f"{only or ''}\0".encode())
    for name in columns:
        h.update(assignment_digest(load_assignment(name, options.assignments_dir), store, digest).encode())
    return h.hexdigest()


# --- the class --------------------------------------------------------------------------------------------

@dataclass
class Student:
    raw: str  # the folder name as found
    id: str  # display form (grades.csv, result.json)
    safe: str  # folder name under --out
    path: Path
    content_hash: str = ""


def _unpack(archive: Path, out: Path) -> Path:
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
    return class_root(final)


def class_root(folder: Path) -> Path:
    """A zip of the class folder holds that folder (or __MACOSX beside it): descend into it, unless its
    own children are assignment folders (then it is a class of one student)."""
    known = set(assignment_names())
    children = [c for c in folder.iterdir() if not c.name.startswith(".") and c.name != "__MACOSX"]
    if len(children) == 1 and children[0].is_dir() and not children[0].is_symlink():
        inner = children[0]
        if not any(c.name in known for c in inner.iterdir()):
            return inner
    return folder


def list_students(root: Path, out: Path) -> list[Student]:
    """Every entry of the class folder is a student (names starting with '.' are skipped), a file or a
    link included: those become graded failure rows."""
    students, seen = [], set()
    out_resolved = out.resolve()
    for entry in sorted(os.listdir(root)):
        path = root / entry
        if entry.startswith(".") or entry == "__MACOSX":
            continue
        if not path.is_symlink() and path.resolve() == out_resolved:
            continue
        safe = safe_id(entry)
        if safe.lower() in seen:  # case-insensitive file systems
            safe = f"{safe}-{hashlib.sha256(entry.encode('utf-8', 'surrogateescape')).hexdigest()[:8]}"
        seen.add(safe.lower())
        students.append(Student(entry, display_id(entry), safe, path))
    return students


def read_result(out: Path, student: Student) -> SubmissionResult | None:
    """The stored result of a student (the one reader, grader.result), or None when absent or unreadable."""
    try:
        doc = json.loads((out / student.safe / RESULT).read_text())
        if not isinstance(doc, dict) or not isinstance(doc.get("assignments"), list):
            return None
        return SubmissionResult.from_json(doc)
    except (OSError, ValueError, KeyError, TypeError):
        return None


def student_status(result: SubmissionResult | None) -> Status | Ungraded:
    """The gradebook's status: the most severe of the student's assignments (grader.result.Status), or
    why the row has no grade."""
    if result is None:
        return Ungraded.NOT_GRADED
    if not result.assignments:
        return Ungraded.UNUSABLE
    return result.status


def status_counts(students, results: dict, always=ALWAYS_COUNTED) -> str:
    """The students counted by status, in :data:`SUMMARY_ORDER` and in words ("1 passed, 2 failed, ..."):
    each status a student has, and those in ``always`` (0 or not)."""
    counts: dict[Status | Ungraded, int] = {}
    for st in students:
        status = student_status(results.get(st.safe))
        counts[status] = counts.get(status, 0) + 1
    shown = set(always)
    return ", ".join(f"{counts.get(k, 0)} {k.student_words}" for k in SUMMARY_ORDER if counts.get(k, 0) or k in shown)


# --- shards: a class graded on several machines (grader merge builds the one gradebook) -------------------

SHARD_FILE = "shard.json"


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


def shard_of(raw: str, n: int) -> int:
    """Which of n shards (1..n) a student belongs to: a hash of the folder name, so it does not
    depend on which other students are there, on the machine or on the order of listing."""
    digest = hashlib.sha256(raw.encode("utf-8", "surrogateescape")).digest()
    return int.from_bytes(digest[:8], "big") % n + 1


def class_hash(students) -> str:
    """The class as every shard must have seen it: all folder names."""
    h = hashlib.sha256()
    for st in students:
        h.update(st.raw.encode("utf-8", "surrogateescape") + b"\0")
    return h.hexdigest()


def shard_manifest(shard, everyone, students, results: dict, columns, shared: str, only) -> str:
    return json.dumps({
        "shard": shard[0], "of": shard[1], "class": class_hash(everyone), "class_size": len(everyone),
        "data_hash": shared, "columns": columns, "assignment": only, "grader_version": __version__,
        # raw: the folder name as Python sees it (json keeps lone surrogates), so merge sorts as one run does
        "students": [{"raw": st.raw, "id": st.id, "safe": st.safe, "graded": st.safe in results}
                     for st in students],
    }, indent=2) + "\n"


# --- the gradebook ----------------------------------------------------------------------------------------

def _cell(text: str) -> str:
    """A spreadsheet runs a cell starting with = + - @ as a formula (CSV injection): quote it."""
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def _number(x: float) -> str:
    return f"{round(float(x), 6):g}"


def gradebook(students: list[Student], results: dict, columns: list[str]) -> str:
    """One row per student. A graded student's assignment that is absent scores 0 and is named in
    not_submitted; an unusable folder or an ungraded student has empty cells (no grade at all)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["student", *columns, "total", "status", "not_submitted"])
    for st in students:
        result = results.get(st.safe)
        assignments = result.assignments if result is not None else []
        scores = {a.name: a.score for a in assignments}
        missing = [a.name for a in assignments if a.status is Status.NOT_SUBMITTED]
        w.writerow([_cell(st.id), *[_number(scores[c]) if c in scores else "" for c in columns],
                    _number(sum(scores.values())), student_status(result).value, " ".join(missing)])
    return buf.getvalue()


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
    options = Options()
    if args.timeout:
        options.timeout = args.timeout
    jobs = max(1, int(args.jobs or 1))
    known = assignment_names(options.assignments_dir)
    if args.assignment and args.assignment not in known:
        raise BatchError(f"unknown assignment {args.assignment!r} (one of: {', '.join(known)})")
    columns = [args.assignment] if args.assignment else known
    try:
        for name in columns:  # a broken YAML stops the batch before anything is graded
            load_assignment(name, options.assignments_dir)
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
                root = _unpack(source, out)
            except ArchiveError as exc:
                raise BatchError(str(exc)) from None
        elif source.is_dir():
            root = source
        else:
            raise BatchError(f"{source}: not a folder or an archive")
        return _grade_class(root, out, args.assignment, columns, options, jobs, args.force,
                            parse_shard(args.shard) if getattr(args, "shard", None) else None)
    finally:
        lock.close()




def _remove_leftovers(out: Path) -> None:
    """Temporary files of a run killed while writing (atomic.write_bytes' .NAME.*.tmp): never a result."""
    for tmp in [*out.glob(".*.tmp"), *out.glob(f"*/.{RESULT}.*.tmp")]:
        try:
            tmp.unlink()
        except OSError:
            pass


def _grade_class(root: Path, out: Path, only, columns, options: Options, jobs: int, force: bool,
                 shard: tuple[int, int] | None = None) -> int:
    started = time.monotonic()
    _remove_leftovers(out)
    everyone = list_students(root, out)  # names under --out are decided on the whole class, shard or not
    students = [st for st in everyone if shard is None or shard_of(st.raw, shard[1]) == shard[0]]
    shared = data_hash(options, columns, only)
    results, todo = {}, []
    for st in students:
        st.content_hash = hashlib.sha256(f"{shared}:{student_hash(st.path)}".encode()).hexdigest()
        stored = None if force else read_result(out, st)
        if stored is not None and stored.content_hash == st.content_hash and stored.student == st.id:
            results[st.safe] = stored
        else:
            todo.append(st)
    progress = Progress(len(todo), len(students) - len(todo))
    problems: dict[str, str] = {}
    abort = threading.Event()
    reasons: list[str] = []
    local = threading.local()  # one isolated worker per pool thread, kept for its students
    workers, lock = [], threading.Lock()

    def worker_of_thread():
        from ..sandbox import Worker, render_threads_for

        if not hasattr(local, "worker"):
            # a fresh (or recycled) worker is warmed before its first student: meshes, references, hints
            local.worker = Worker(render_threads=render_threads_for(jobs), warm_up=(
                "grader.jobs.warm", {"assignments": columns, "assignments_dir": options.assignments_dir,
                                     "images_dir": options.images_dir, "solutions_dir": options.solutions_dir}))
            with lock:
                workers.append(local.worker)
        return local.worker

    def grade_student(st: Student) -> None:
        if abort.is_set():
            return
        t0 = time.monotonic()
        try:
            # a scene that overran its time limit is retried inside (grader/pacing.py)
            result, problem = grade_one(st, only, options, worker_of_thread())
        except _Abort as exc:
            reasons.append(str(exc))
            abort.set()
            return
        except Exception as exc:  # a grader bug must not stop the class: record, retry next run
            result, problem = None, f"internal grader error: {type(exc).__name__}: {exc}"
        if result is not None:
            result.student, result.content_hash = st.id, st.content_hash
            write_text(out / st.safe / RESULT, json.dumps(result.to_json(), indent=2) + "\n")
        with lock:
            if result is not None:
                results[st.safe] = result
            else:
                problems[st.id] = problem
        progress.step(st, student_status(result).value, time.monotonic() - t0)

    interrupted = False
    pool = ThreadPoolExecutor(max_workers=max(1, min(jobs, len(todo))), thread_name_prefix="grade")
    try:
        futures = [pool.submit(grade_student, st) for st in todo]
        for future in futures:
            while not future.done():  # a short wait keeps Ctrl-C responsive
                wait([future], timeout=0.2)
    except KeyboardInterrupt:  # workers die with us (PR_SET_PDEATHSIG); results so far are kept
        interrupted = True
        abort.set()
        reasons.append("interrupted")
    finally:
        pool.shutdown(wait=not interrupted, cancel_futures=True)
        for w in workers:
            w.close()
    progress.finish()
    write_text(out / GRADEBOOK, gradebook(students, results, columns))
    if shard is not None:
        write_text(out / SHARD_FILE, shard_manifest(shard, everyone, students, results, columns, shared, only))
    if interrupted:
        print(f"interrupted: {len(results)} of {len(students)} results kept; run the same command again to finish",
              file=sys.stderr)
        return 130
    if reasons:
        print(f"grader: {reasons[0]}", file=sys.stderr)
        return EXIT_UNUSABLE
    print(summary(students, results, len(todo), time.monotonic() - started, jobs))
    for sid, problem in sorted(problems.items()):
        print(f"  not graded: {sid}: {problem} (run again to retry)")
    print(f"gradebook: {out / GRADEBOOK}")
    return EXIT_INCOMPLETE if problems else EXIT_COMPLETE


def summary(students, results: dict, graded: int, seconds: float, jobs: int) -> str:
    kept = len(students) - graded
    rate = f", {seconds / graded:.2f} s per student with --jobs {jobs}" if graded else ""
    return (f"{len(students)} students: {status_counts(students, results)}\n"
            f"graded {graded}, kept {kept} unchanged, in {seconds:.1f} s{rate}")
