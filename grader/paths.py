"""Where the grader's data lives: a course folder.

A course folder holds ``assignments/*.yaml`` (and their handouts and models),
``reference/solutions/<assignment>/``, ``reference/images/`` (built),
``student_template/<assignment>/`` and a mistake corpus (``corpus/<assignment>/<case>/``,
or ``tests/corpus/`` as in this repository). The repository holding the package is the
lecture's course; ``GRADER_HOME=DIR`` points every verb at another one (``grader init DIR``
writes a skeleton). No pyproject.toml is needed there.
"""

import os
from pathlib import Path

PACKAGE_ROOT = Path(__file__).resolve().parent.parent
HOME = Path(os.environ.get("GRADER_HOME") or PACKAGE_ROOT)
ASSIGNMENTS_DIR = HOME / "assignments"
REFERENCE_DIR = HOME / "reference"
SOLUTIONS_DIR = REFERENCE_DIR / "solutions"
IMAGES_DIR = REFERENCE_DIR / "images"
MISTAKES_DIR = REFERENCE_DIR / "mistakes"  # renders of known mistakes, behind the diagnosis hints
MANIFEST = "manifest.json"  # the index of reference/images/ and of reference/mistakes/
TEMPLATE_DIR = HOME / "student_template"
CORPUS_DIR = HOME / "corpus" if (HOME / "corpus").is_dir() or not (HOME / "tests" / "corpus").is_dir() \
    else HOME / "tests" / "corpus"


def course_problem(home: Path = HOME) -> str | None:
    """Why ``home`` is not a course folder (a sentence naming it), or None when it is one."""
    named = "GRADER_HOME=" if os.environ.get("GRADER_HOME") else "the grader's folder "
    if not home.is_dir():
        return f"{named}{home}: no such folder"
    assignments = home / "assignments"
    if not assignments.is_dir():
        return (f"{named}{home} is not a course folder: it has no assignments/ folder "
                f"('grader init DIR' writes a course skeleton)")
    if not any(assignments.glob("*.yaml")):
        return f"{named}{home} is not a course folder: {assignments} holds no assignment (.yaml) files"
    return None
