"""Shared fixtures: real renders through the same isolated worker the CLI uses.

``worker`` is one spawn'd worker for the whole session (a GL context is created once);
``grade_folder`` grades a submission folder through it and returns the result document.
``write_submission`` lays out shader files in a temporary submission folder. ``COURSE`` is the
repository's own course (grader.course.Course), which every test grades against unless it builds
its own (``linked_course``, or a course folder of its own under tmp_path).
"""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
import subprocess
import sys
from pathlib import Path

import pytest

# Every test renders for real: the graded-document cache (grader/cache.py) would answer a
# repeated grading from disk. Workers and CLI subprocesses inherit this; the cache's own
# tests turn it back on explicitly.
os.environ.setdefault("GRADER_NO_CACHE", "1")
# No test reads or writes the user's own caches, state or logs (the document cache, Mesa's shader
# cache, the grader's error logs): each test process gets empty ones, removed when it ends.
_HOME_DIRS = tempfile.mkdtemp(prefix="grader-tests-")
atexit.register(shutil.rmtree, _HOME_DIRS, True)
os.environ["XDG_CACHE_HOME"] = os.path.join(_HOME_DIRS, "cache")
os.environ["XDG_STATE_HOME"] = os.path.join(_HOME_DIRS, "state")

ROOT = Path(__file__).resolve().parent.parent
COURSE = __import__("grader.course", fromlist=["Course"]).Course(ROOT)  # the repository's own course
SOLUTIONS = COURSE.solutions_dir
# every assignment the repository ships, in the course's order: nothing here names them one by one
ASSIGNMENTS = tuple(COURSE.names())


@pytest.fixture(scope="session")
def worker():
    from grader.sandbox import Worker

    w = Worker()
    w.start()
    yield w
    w.close()


@pytest.fixture(scope="session")
def grade_folder(worker):
    from grader import runner

    def grade(path, assignment=None, course=COURSE, **options):
        """The document of what the folder holds, graded against ``course``: the engine's tests grade one
        assignment at a time, so the assignments it lacks ("not submitted", tests/test_cli.py) are left out here."""
        options = runner.Options(course, **options)
        document = runner.grade_folder(Path(path), assignment, options, worker=worker).result.to_json()
        document["assignments"] = [a for a in document["assignments"] if a.get("status") != "not_submitted"]
        return document

    return grade


def write_files(folder: Path, files: dict) -> Path:
    """Write {"relative/path": text} under ``folder`` (a course folder, a submission) and return it."""
    for name, text in files.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(text)
    return folder


def course_env(course: Path) -> dict:
    """The environment that points every verb at the course folder ``course`` (GRADER_HOME, as an instructor
    sets it; ``grader --course DIR`` is the same)."""
    return dict(os.environ, GRADER_HOME=str(course))


def linked_course(home: Path, images: bool = True):
    """A course folder at ``home`` (a grader.course.Course): its own ``assignments/`` where the test wrote one
    (edited copies), else the repository's; the repository's solutions, hints, templates and, unless
    ``images`` is false, reference images linked in."""
    from grader.course import Course

    home.mkdir(parents=True, exist_ok=True)
    reference = home / "reference"
    reference.mkdir(exist_ok=True)
    parts = ["assignments", "student_template", "reference/solutions", "reference/mistakes"]
    for part in parts + (["reference/images"] if images else []):
        if not (home / part).exists():
            (home / part).symlink_to(ROOT / part, target_is_directory=True)
    return Course(home)


def lay_out(root: Path, files: dict) -> Path:
    """Write {"blinn_phong": (vert, frag)} (text, bytes or None for a missing file) as a submission folder."""
    for assignment, (vert, frag) in files.items():
        folder = root / assignment
        folder.mkdir(parents=True, exist_ok=True)
        for name, text in (("shader.vert", vert), ("shader.frag", frag)):
            if text is None:
                continue
            (folder / name).write_bytes(text if isinstance(text, bytes) else text.encode())
    return root


@pytest.fixture
def write_submission(tmp_path):
    """write_submission({"blinn_phong": (vert_text, frag_text)}) -> submission folder."""

    def write(files: dict, root: Path | None = None) -> Path:
        return lay_out(root or tmp_path / "submission", files)

    return write


def solution(assignment: str) -> tuple[str, str]:
    folder = SOLUTIONS / assignment
    return (folder / "shader.vert").read_text(), (folder / "shader.frag").read_text()


def run_cli(*args, cwd=None, timeout=300, env=None):
    """Run the real console entry point (python -m grader) and return the CompletedProcess."""
    return subprocess.run([sys.executable, "-m", "grader", *map(str, args)], cwd=cwd or ROOT, capture_output=True,
                          text=True, timeout=timeout, env=env)


def copy_solution(assignment: str, dest: Path) -> Path:
    dest.mkdir(parents=True, exist_ok=True)
    for name in ("shader.vert", "shader.frag"):
        shutil.copy(SOLUTIONS / assignment / name, dest / name)
    return dest
