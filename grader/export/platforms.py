"""What the Gradescope and PrairieLearn bundles tell the instructor, and PrairieLearn's example questions.

The figures are measured (docs/batch-grading.md, "Gradescope", "PrairieLearn"): the memory peak of
one submission's whole process tree, and the worst case of the scene time limits
(grader/pacing.py) that the platforms' job timeouts must leave room for.
"""

from __future__ import annotations

import json
import uuid

from .. import __version__
from ..course.model import DEFAULT_FILES
from ..timelimits import FLOOR_S
from ..sandbox import DEFAULT_TIMEOUT_S

# measured with scripts/peak_memory.py (GRADER_NO_CACHE=1, three runs each, within 3 MB): the bundle's
# run_autograder (a fresh worker per assignment) on the five assignments of student_template/ (every
# scene fails: the comparison and the hint matching are the costly path) and on the five solutions;
# (PSS, RSS) of the process tree. One worker for all five peaked at (830, 916) on the failing one.
PEAK_MEMORY_MB = {"failing": (270, 359), "passing": (109, 197), "one_worker_failing": (830, 916)}
RECOMMENDED_MEMORY_GB = 1.0
# one assignment whose every scene loops forever: the floor, then per scene a fresh worker, the
# reference's measurement and its limit, twice for the first: 8.4 and 11.5 s measured at load 5 here
WORST_SECONDS_PER_ASSIGNMENT = 30
PRAIRIELEARN_TIMEOUT_S = 120  # one assignment per question: the worst case above, a compiler hang (--timeout) and start-up


def _two(files: tuple) -> str:
    return f"`{files[0]}` and `{files[1]}`"


def gradescope_readme(assignments: list[str], only: str | None, files=None) -> str:
    """``files``: assignment -> its (vertex, fragment) file names (Course.shader_files; the defaults where None)."""
    files_of = files or (lambda name: DEFAULT_FILES)
    names = ", ".join(assignments)
    budget = max(300, 2 * len(assignments) * max(WORST_SECONDS_PER_ASSIGNMENT, int(DEFAULT_TIMEOUT_S)))
    named = {a: tuple(files_of(a)) for a in assignments}
    if only:
        layout = f"{_two(named[only])} directly (or a folder `{only}/` holding them)"
    elif len(set(named.values())) == 1:
        layout = ("one folder per assignment (" + ", ".join(f"`{a}/`" for a in assignments) + "), each with "
                  f"{_two(named[assignments[0]])}; a zip of one wrapping folder is looked through")
    else:
        layout = ("one folder per assignment (" + ", ".join(f"`{a}/` with {_two(f)}" for a, f in named.items()) +
                  "); a zip of one wrapping folder is looked through")
    return f"""# shader-grader {__version__}: Gradescope autograder

Upload this zip as the assignment's autograder ("Zip file upload"). It grades: {names}.

## Settings

| Gradescope setting | value | why |
|---|---|---|
| Base image | Ubuntu 22.04 (Python 3.10) or Debian 12 | `setup.sh` installs `system-packages.txt` with apt; the grader supports Python 3.10-3.13 |
| Memory | {RECOMMENDED_MEMORY_GB:g} GB (the default 768 MB fits) | measured peak of one submission, its whole process tree: {PEAK_MEMORY_MB['failing'][0]} MB (PSS; {PEAK_MEMORY_MB['failing'][1]} MB RSS) when every scene of {len(assignments)} assignments fails, {PEAK_MEMORY_MB['passing'][0]} MB ({PEAK_MEMORY_MB['passing'][1]} MB RSS) when all pass; `run_autograder` grades each assignment in a fresh worker (`--worker-per-assignment`): one worker for all peaked at {PEAK_MEMORY_MB['one_worker_failing'][0]} MB (PSS), over the default |
| Autograder timeout | at least {budget // 60} minutes | a shader that loops forever in every scene cost 8-12 s per assignment under the scene time limits (measured at load 5; budgeted at {WORST_SECONDS_PER_ASSIGNMENT} s); a compiler that hangs costs `--timeout` ({DEFAULT_TIMEOUT_S:g} s) |
| Release | hidden scenes are `after_due_date` tests | before the deadline a student sees the visible points and "hidden scenes are graded after the deadline", never the total |

Students submit {layout}. Missing assignments are graded "not submitted" with 0 points.

## What happens

- `setup.sh` (once, when Gradescope builds the image, as root): installs `system-packages.txt`, creates
  `/autograder/venv` with the pinned `requirements.txt`, opens an EGL context and runs
  `grader reference verify`: an image whose Mesa renders the reference solutions differently from the
  stored references fails to build, rather than grading students against the wrong images.
- `run_autograder` (per submission): `grader check /autograder/submission --gradescope
  /autograder/results/results.json`. It always leaves a results.json. When the grading machine fails
  (no OpenGL, a worker that cannot start, the grader's own error, a broken Python) the student reads
  "The autograder failed: a problem on the grading server, not in your submission"; the details are
  in a test visible to staff only and in the autograder log.
- Each scene's render has a time limit of {FLOOR_S:g} s, or 100 x the reference solution's own render
  time measured on the same machine at that moment if more; an overrun is retried once and costs only
  that scene.

The bundle holds the solutions (for `reference verify` and the time limits; students never see the
image) and every reference image, hidden ones included.
"""


def prairielearn_readme(assignments: list[str]) -> str:
    return f"""# shader-grader {__version__}: PrairieLearn external grader

- `image/`: the Docker build context of the grading image. `Dockerfile` copies it to `/grader` and runs
  `setup.sh` (the same script and package list as the Gradescope bundle), which ends with
  `grader reference verify`, so an image whose Mesa renders differently fails to build.
  Build and push it where your PrairieLearn can pull it:

      docker build -t YOURORG/shader-grader:{__version__} image/
      docker push YOURORG/shader-grader:{__version__}

- `questions/<assignment>/`: one example question per assignment ({", ".join(assignments)}). Copy
  them into your course's `questions/` and set `externalGradingOptions.image` in each `info.json`
  to the image you pushed. The entrypoint is `/grader/run_prairielearn`; it reads the assignment's
  name from the question's `tests/assignment` and grades the two uploaded files.

Results: `gradable: false` when the grading machine failed (no OpenGL, the grader's own error, a
broken Python): the attempt costs the student nothing. A compile error is also not gradable (it is
the student's to fix, at no cost). Hidden scenes are left out of the test list and the message says
"hidden scenes are graded after the deadline"; the score includes them (it is the grade).

The job timeout in the questions is {PRAIRIELEARN_TIMEOUT_S} s (PrairieLearn's default is 30 s, its
maximum 600 s): a shader that loops forever in every scene cost 8-12 s (measured; budgeted at
{WORST_SECONDS_PER_ASSIGNMENT} s) under the scene time limits, a compiler that hangs {DEFAULT_TIMEOUT_S:g} s. Memory: one assignment's
grading peaks under the {PEAK_MEMORY_MB['failing'][0]} MB (PSS) measured for a whole failing submission (the
entrypoint grades each assignment in a fresh worker).
"""


def question_files(name: str, title: str, files: tuple = DEFAULT_FILES) -> list[tuple[str, bytes, bool]]:
    """An example question: its upload asks for the assignment's two files by name (``files``), which the
    entrypoint grades where PrairieLearn puts them (the submission's top: ``check --assignment``)."""
    base = f"questions/{name}"
    info = {
        "uuid": str(uuid.uuid5(uuid.NAMESPACE_URL, f"shader-grader/{name}")),  # the same on every export
        "title": title,
        "topic": "Shading",
        "tags": ["glsl", "shader-grader"],
        "type": "v3",
        "singleVariant": True,
        "gradingMethod": "External",
        "externalGradingOptions": {
            "enabled": True,
            "image": f"YOURORG/shader-grader:{__version__}",
            "entrypoint": "/grader/run_prairielearn",
            "timeout": PRAIRIELEARN_TIMEOUT_S,
        },
    }
    html = f"""<pl-question-panel>
  <p>{title}: upload your vertex shader <code>{files[0]}</code> and your fragment shader
  <code>{files[1]}</code> (<code>#version 330 core</code>). The handout lists the scenes and the uniforms the
  grader sets.</p>
</pl-question-panel>

<pl-file-upload file-names="{files[0]}, {files[1]}"></pl-file-upload>

<pl-submission-panel>
  <pl-external-grader-results></pl-external-grader-results>
  <pl-file-preview></pl-file-preview>
</pl-submission-panel>
"""
    return [(f"{base}/info.json", (json.dumps(info, indent=2) + "\n").encode(), False),
            (f"{base}/question.html", html.encode(), False),
            (f"{base}/tests/assignment", f"{name}\n".encode(), False)]


def prairielearn_questions(course, assignments: list[str]) -> list[tuple[str, bytes, bool]]:
    files = []
    for name in assignments:
        a = course.load(name)
        files += question_files(name, a.title, a.files)
    return files
