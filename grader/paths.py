"""Where the grader's data lives: the repository (or an installed bundle) holding the package.

GRADER_HOME overrides it, so a Gradescope bundle or a TA's course fork can point the
same package at its own assignments and references.
"""

import os
from pathlib import Path

HOME = Path(os.environ.get("GRADER_HOME") or Path(__file__).resolve().parent.parent)
ASSIGNMENTS_DIR = HOME / "assignments"
REFERENCE_DIR = HOME / "reference"
SOLUTIONS_DIR = REFERENCE_DIR / "solutions"
IMAGES_DIR = REFERENCE_DIR / "images"
MISTAKES_DIR = REFERENCE_DIR / "mistakes"  # renders of known mistakes, behind the diagnosis hints
TEMPLATE_DIR = HOME / "student_template"
