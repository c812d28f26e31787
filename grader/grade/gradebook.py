"""The gradebook's data, shared by ``grader grade`` and ``grader merge``: who the students are, what
decides whether a stored result is current, the CSV, and the shard manifest.

A student is a folder (or a file, or a link) of the class folder: its name is the id
(:func:`display_id`), :func:`safe_id` the folder under ``--out``. A stored result is current when
its ``content_hash`` is :func:`content_hash` of the student's files (:func:`student_hash`) and the
course data and options (:func:`data_hash`). The CSV has, after its header, the
:data:`POINTS_POSSIBLE` row (each assignment's maximum, Canvas's own convention) and then one row per
student, its ``status`` a :class:`grader.result.Status` or, for a row with no grade at all, a
:class:`grader.result.Ungraded`. A shard's ``shard.json`` lists its students, the maxima and the hashes
every shard must share (:func:`class_hash`, :func:`data_hash`), which ``grader merge`` checks.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import re
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import __version__
from ..result import Status, SubmissionResult, Ungraded

if TYPE_CHECKING:
    from collections.abc import Iterable

    from ..course import Course
    from ..runner import Options

RESULT = "result.json"
GRADEBOOK = "grades.csv"
SHARD_FILE = "shard.json"
# the first cell of grades.csv's second row, the maximum points of each assignment: the words and the place
# (right after the header) of Canvas's gradebook CSV, whose importer takes a row whose first cell holds them
# for the points possible (instructure/canvas-lms lib/gradebook_importer.rb); the project's own readers
# know the row by its place, so a student folder of that name is still a student
POINTS_POSSIBLE = "Points Possible"
# files larger than this are hashed by their size alone: the grader refuses any source over
# glsl.MAX_SOURCE_BYTES (256 KiB) by its size, so their bytes decide nothing (and a clock never decides identity)
HASH_FILE_LIMIT = 1 << 20
HASH_ENTRY_LIMIT = 5000  # entries per student folder that take part in the hash
# the class summary's order (grader grade's closing lines, grader merge's), and the counts it always shows
SUMMARY_ORDER: tuple[Status | Ungraded, ...] = (
    Status.PASSED, Status.FAILED, Status.COMPILE_ERROR, Status.CRASHED, Status.TIMED_OUT, Status.MISSING,
    Status.ERROR, Status.NOT_SUBMITTED, Ungraded.UNUSABLE, Ungraded.NOT_GRADED)
ALWAYS_COUNTED = (Status.PASSED, Status.FAILED, Status.COMPILE_ERROR, Status.CRASHED, Status.TIMED_OUT)


# --- students: ids and safe ids ---------------------------------------------------------------------------

@dataclass
class Student:
    raw: str  # the folder name as found
    id: str  # display form (grades.csv, result.json)
    safe: str  # folder name under --out
    path: Path
    content_hash: str = ""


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


# --- hashes: what decides whether a stored result is current ----------------------------------------------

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

    course = options.course
    store = ReferenceStore(course.images_dir, course.solutions_dir, files=course.shader_files)
    mistakes = MistakeStore(course.mistakes_dir)
    digest = mistakes.digest if mistakes.manifest else ""
    h = hashlib.sha256(f"{options.timeout!r}\0{options.scene_floor_s!r}\0{options.scene_factor!r}\0"
                       f"{only or ''}\0".encode())
    for name in columns:
        h.update(assignment_digest(course.load(name), store, digest).encode())
    return h.hexdigest()


def content_hash(shared: str, student: Student) -> str:
    """The ``content_hash`` a current result of ``student`` carries: its files and ``shared`` (:func:`data_hash`)."""
    return hashlib.sha256(f"{shared}:{student_hash(student.path)}".encode()).hexdigest()


def class_hash(students: Iterable[Student]) -> str:
    """The class as every shard must have seen it: all folder names."""
    h = hashlib.sha256()
    for st in students:
        h.update(st.raw.encode("utf-8", "surrogateescape") + b"\0")
    return h.hexdigest()


# --- stored results ---------------------------------------------------------------------------------------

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


def status_counts(students: Iterable[Student], results: dict[str, SubmissionResult],
                  always: Iterable[Status | Ungraded] = ALWAYS_COUNTED) -> str:
    """The students counted by status, in :data:`SUMMARY_ORDER` and in words ("1 passed, 2 failed, ..."):
    each status a student has, and those in ``always`` (0 or not)."""
    counts: dict[Status | Ungraded, int] = {}
    for st in students:
        status = student_status(results.get(st.safe))
        counts[status] = counts.get(status, 0) + 1
    shown = set(always)
    return ", ".join(f"{counts.get(k, 0)} {k.student_words}" for k in SUMMARY_ORDER if counts.get(k, 0) or k in shown)


# --- the CSV ----------------------------------------------------------------------------------------------

def _cell(text: str) -> str:
    """A spreadsheet runs a cell starting with = + - @ as a formula (CSV injection): quote it."""
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def _number(x: float) -> str:
    return f"{round(float(x), 6):g}"


def max_points(course: Course, columns: list[str]) -> dict[str, float]:
    """Each assignment's maximum: the points of all its scenes, hidden ones included (the TA's view, the
    ``max_score`` of every result ``grader grade`` stores)."""
    return {name: float(course.load(name).max_score) for name in columns}


def gradebook(students: list[Student], results: dict[str, SubmissionResult], columns: list[str],
              maxima: dict[str, float]) -> str:
    """The header, the :data:`POINTS_POSSIBLE` row (``maxima``: each column's maximum, and their sum as
    the total's; empty status and not_submitted), then one row per student. A graded student's
    assignment that is absent scores 0 and is named in not_submitted; an unusable folder or an ungraded
    student has empty cells (no grade at all)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["student", *columns, "total", "status", "not_submitted"])
    w.writerow([POINTS_POSSIBLE, *[_number(maxima[c]) for c in columns], _number(sum(maxima[c] for c in columns)),
                "", ""])
    for st in students:
        result = results.get(st.safe)
        assignments = result.assignments if result is not None else []
        scores = {a.name: a.score for a in assignments}
        missing = [a.name for a in assignments if a.status is Status.NOT_SUBMITTED]
        w.writerow([_cell(st.id), *[_number(scores[c]) if c in scores else "" for c in columns],
                    _number(sum(scores.values())), student_status(result).value, " ".join(missing)])
    return buf.getvalue()


# --- shards: a class graded on several machines (grader merge builds the one gradebook) -------------------

# what every shard's manifest must agree on (grader merge refuses shards that differ)
SHARD_AGREE = ("of", "class", "class_size", "data_hash", "columns", "max_points", "assignment", "grader_version")


def shard_of(raw: str, n: int) -> int:
    """Which of n shards (1..n) a student belongs to: a hash of the folder name, so it does not
    depend on which other students are there, on the machine or on the order of listing."""
    digest = hashlib.sha256(raw.encode("utf-8", "surrogateescape")).digest()
    return int.from_bytes(digest[:8], "big") % n + 1


def shard_manifest(shard: tuple[int, int], everyone: list[Student], students: list[Student],
                   results: dict[str, SubmissionResult], columns: list[str], maxima: dict[str, float], shared: str,
                   only: str | None) -> str:
    """shard.json: which shard of how many, what every shard shares (:data:`SHARD_AGREE`: the hashes, the
    columns and their maxima, which merge writes into the gradebook), and this shard's students."""
    manifest: dict[str, Any] = {
        "shard": shard[0], "of": shard[1], "class": class_hash(everyone), "class_size": len(everyone),
        "data_hash": shared, "columns": columns, "max_points": {c: maxima[c] for c in columns}, "assignment": only,
        "grader_version": __version__,
        # raw: the folder name as Python sees it (json keeps lone surrogates), so merge sorts as one run does
        "students": [{"raw": st.raw, "id": st.id, "safe": st.safe, "graded": st.safe in results}
                     for st in students],
    }
    return json.dumps(manifest, indent=2) + "\n"


def shard_students(folder: Path, manifest: dict[str, Any]) -> list[Student]:
    """The students a shard's manifest lists, their files in that shard's folder."""
    return [Student(entry["raw"], entry["id"], entry["safe"], folder / entry["safe"])
            for entry in manifest["students"]]
