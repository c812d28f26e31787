"""What the Gradescope and PrairieLearn bundles tell the instructor, and PrairieLearn's questions.

The memory figures are measured when the bundle is exported, on the course being exported
(grader/export/memory.py), or the README says they were not; the time budget is the worst case of the
scene time limits (grader/pacing.py) that the platforms' job timeouts must leave room for, measured on
the lecture's course (docs/batch-grading.md, "Time limits").
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import uuid

from .. import __version__
from ..course.model import DEFAULT_FILES
from ..timelimits import FLOOR_S
from ..sandbox import DEFAULT_TIMEOUT_S

GRADESCOPE_DEFAULT_MEMORY_MB = 768  # Gradescope's default container memory (its documentation)
# one assignment whose every scene loops forever: the floor, then per scene a fresh worker, the
# reference's measurement and its limit, twice for the first: 8.4 and 11.5 s measured at load 5 here
WORST_SECONDS_PER_ASSIGNMENT = 30
PRAIRIELEARN_TIMEOUT_S = 120  # one assignment per question: the worst case above, a compiler hang (--timeout) and start-up
DEFAULT_TOPIC = "Shading"
TAGS = ("glsl", "shader-grader")
UUID_NAMESPACE = uuid.uuid5(uuid.NAMESPACE_URL, "shader-grader")
# a Docker image reference: [host[:port]/]path[:tag], the path in lower case (Docker's own grammar, simplified:
# the first component is a registry host only where it has a "." or a ":port" or is "localhost", as Docker reads it)
IMAGE_HOST = r"(?:(?:[A-Za-z0-9-]+\.)+[A-Za-z0-9-]+(?::[0-9]+)?|localhost(?::[0-9]+)?|[A-Za-z0-9-]+:[0-9]+)/"
IMAGE_NAME = re.compile(rf"^(?:{IMAGE_HOST})?[a-z0-9]+(?:[._-]+[a-z0-9]+)*(?:/[a-z0-9]+(?:[._-]+[a-z0-9]+)*)*"
                        r"(?::[A-Za-z0-9_][A-Za-z0-9_.-]{0,127})?$")


def course_identity(course, given: str | None) -> tuple[str, bool]:
    """(the course's id, whether it was derived): ``--course-id`` as given, else ``course-`` and 12 hex digits
    of the SHA-256 of the course's assignment names (sorted; all of them, whichever are exported): two
    courses whose assignments differ never share it, and re-exporting keeps it until an assignment is
    added or removed (the README says to pass it as --course-id from then on)."""
    if given:
        return given, False
    digest = hashlib.sha256("\n".join(sorted(course.names())).encode()).hexdigest()[:12]
    return f"course-{digest}", True


def question_uuid(course_id: str, assignment: str) -> str:
    """The same on every export of the same course and assignment; another course's differs."""
    return str(uuid.uuid5(UUID_NAMESPACE, f"{course_id}/{assignment}"))


def slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or "course"


def default_image(course_id: str) -> str:
    return f"shader-grader-{slug(course_id)}:{__version__}"


def check_image(name: str) -> str | None:
    """Why ``name`` is not a Docker image reference PrairieLearn can pull, or None."""
    if not IMAGE_NAME.match(name) or len(name) > 255:
        return (f"--image {name!r} is not a Docker image name (e.g. youraccount/shader-grader:{__version__}: "
                f"lower case, an optional registry host first and :tag last)")
    return None


# --- memory: measured at export, or said not to be --------------------------------------------------

def memory_words(measured: dict | None) -> str:
    """One sentence on the measured peak, or why there is none (never a figure that was not measured)."""
    if not measured or not measured.get("measured"):
        why = (measured or {}).get("reason") or "the export was run with --no-measure-memory"
        return (f"not measured ({why}). Export again on a machine where `grader check` runs, without "
                f"`--no-measure-memory`, to measure this course's peak")
    runs = measured["runs"]
    parts = []
    for kind, words in (("failing", "grading `student_template/` (every scene fails: the costly path)"),
                        ("passing", "grading the solutions (every scene passes)")):
        if kind in runs:
            r = runs[kind]
            count = len(r["assignments"])
            parts.append(f"{r['pss_mb']} MB PSS ({r['rss_mb']} MB RSS) {words}, {count} "
                         f"assignment{'' if count == 1 else 's'}")
    missing = f"; not measured: {measured['reason']}" if measured.get("reason") else ""
    return (f"measured when this bundle was exported ({measured.get('renderer') or 'renderer unknown'}, Python "
            f"{measured.get('python')}): one submission's whole process tree, a fresh worker per assignment as "
            f"the entrypoint runs it, peaked at " + "; ".join(parts) + missing)


def recommended_memory_mb(measured: dict | None) -> int | None:
    """Gradescope's default 768 MB when the measured RSS peak is under three quarters of it, else 1.5 x the
    peak rounded up to 256 MB; None when nothing was measured."""
    from .memory import worst_rss_mb

    worst = worst_rss_mb(measured or {})
    if worst is None:
        return None
    if worst <= 0.75 * GRADESCOPE_DEFAULT_MEMORY_MB:
        return GRADESCOPE_DEFAULT_MEMORY_MB
    return int(math.ceil(1.5 * worst / 256) * 256)


def _two(files: tuple) -> str:
    return f"`{files[0]}` and `{files[1]}`"


GRADESCOPE_RULE = ("Gradescope's specification of results.json (\"Autograder Specifications\") says: `hidden`: \"test "
                   "case will never be shown to students\"; `after_due_date`: \"test case will be shown after the "
                   "assignment's due date has passed\"; \"If test cases are hidden, students will not be able to "
                   "see their total score\" (an earlier version adds: \"Test cases with visibility set to `hidden` "
                   "don't affect this, since they should only be used for tests which don't contribute points to "
                   "the total\"); and the top-level `score`: \"Overrides total of tests if specified\"")


def gradescope_readme(assignments: list[str], only: str | None, files=None, measured: dict | None = None,
                      released: bool = False) -> str:
    """``files``: assignment -> its (vertex, fragment) file names (Course.shader_files; the defaults where None);
    ``measured``: grader/export/memory.py's measurement of this course (None: not measured); ``released``:
    exported with --release-hidden."""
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
    memory = recommended_memory_mb(measured)
    memory_value = "not measured" if memory is None else (
        f"{memory} MB (the default)" if memory == GRADESCOPE_DEFAULT_MEMORY_MB else f"at least {memory} MB")
    if released:
        release = ("**released** (exported with `--release-hidden`): the hidden scenes are visible tests and "
                   "count; the score is every scene's")
    else:
        release = ("**not released**: the score and the output are the visible scenes'; each hidden scene is a "
                   "staff-only test (`visibility: hidden`, 0 of 0 points) whose output gives its result. To "
                   "release: export again with `--release-hidden`, upload that zip, then \"Regrade All "
                   "Submissions\"")
    return f"""# shader-grader {__version__}: Gradescope autograder

Upload this zip as the assignment's autograder ("Zip file upload"). It grades: {names}.

## Settings

| Gradescope setting | value | why |
|---|---|---|
| Base image | Ubuntu 22.04 (Python 3.10) or Debian 12 | `setup.sh` installs `system-packages.txt` with apt; the grader supports Python 3.10-3.13 |
| Memory | {memory_value} | {memory_words(measured)}; the value is the default 768 MB when the RSS peak is under 3/4 of it, else 1.5 x the peak |
| Autograder timeout | at least {budget // 60} minutes | a shader that loops forever in every scene cost 8-12 s per assignment under the scene time limits (measured on the lecture's course at load 5; budgeted at {WORST_SECONDS_PER_ASSIGNMENT} s); a compiler that hangs costs `--timeout` ({DEFAULT_TIMEOUT_S:g} s) |
| Assignment points | the visible scenes' total before the release | before it the autograder's score is the visible scenes' points, so a submission that passes them all has full marks |

Students submit {layout}. Missing assignments are graded "not submitted" with 0 points.

## Hidden scenes

This autograder is {release}.

{GRADESCOPE_RULE}. So before the release the top-level `score` is the visible scenes' points, the
hidden tests carry none, and no `output` a student sees adds a hidden result up: a submission tuned to
the visible scenes gets full marks until the release, and loses the hidden points after it.

## What happens

- `setup.sh` (once, when Gradescope builds the image, as root): installs `system-packages.txt`, creates
  `/autograder/venv` with the pinned `requirements.txt`, opens an EGL context and runs
  `grader reference verify`: an image whose Mesa renders the reference solutions differently from the
  stored references fails to build, rather than grading students against the wrong images.
- `run_autograder` (per submission): `grader check /autograder/submission --gradescope
  /autograder/results/results.json`{" --release-hidden" if released else ""}. It always leaves a results.json. When the grading machine fails
  (no OpenGL, a worker that cannot start, the grader's own error, a broken Python) the student reads
  "The autograder failed: a problem on the grading server, not in your submission"; the details are
  in a test visible to staff only and in the autograder log.
- Each scene's render has a time limit of {FLOOR_S:g} s, or 100 x the reference solution's own render
  time measured on the same machine at that moment if more; an overrun is retried once and costs only
  that scene.

The bundle holds the solutions (for `reference verify` and the time limits; students never see the
image) and every reference image, hidden ones included.
"""


def topics_file(topic: str) -> dict:
    """What the questions name, for the PrairieLearn course's infoCourse.json ("topics" and "tags")."""
    return {"topics": [{"name": topic, "color": "blue1",
                        "description": "GLSL shader assignments, graded by shader-grader"}],
            "tags": [{"name": tag, "color": "gray1", "description": "graded by shader-grader"} for tag in TAGS]}


def prairielearn_readme(assignments: list[str], *, image: str | None = None, topic: str = DEFAULT_TOPIC,
                        course_id: str = "", derived_id: bool = True, measured: dict | None = None,
                        released: bool = False) -> str:
    image = image or default_image(course_id or "course")
    topic_entry = json.dumps(topics_file(topic)["topics"][0])
    tag_entries = ", ".join(json.dumps(t) for t in topics_file(topic)["tags"])
    identity = (f"`{course_id}`, derived from the course's assignment names: it changes when an assignment is "
                f"added or removed, so from now on export with `--course-id {course_id}` to keep these uuids"
                if derived_id else f"`{course_id}` (`--course-id`)")
    state = ("**released** (`tests/release_hidden` is `true`): every scene counts and is listed" if released else
             "**not released** (`tests/release_hidden` is `false`): the score, the message and the tests are the "
             "visible scenes' alone")
    return f"""# shader-grader {__version__}: PrairieLearn external grader

## 1. Build and push the grading image

`image/` is the Docker build context: `Dockerfile` copies it to `/grader` and runs `setup.sh` (the
same script and package list as the Gradescope bundle), which ends with `grader reference verify`, so
an image whose Mesa renders differently fails to build. Every question's `info.json` names it
`{image}` (export with `--image NAME` for another name):

    docker build -t {image} image/
    docker push {image}

Push it where your PrairieLearn pulls images from (for Docker Hub, the name starts with your account:
export with `--image youraccount/shader-grader:{__version__}`), then sync the course's images in
PrairieLearn.

## 2. Copy the questions

`questions/<assignment>/` is one question per assignment ({", ".join(assignments)}): copy them into
your course's `questions/` as they are. Each has `info.json` (uuid, title, topic `{topic}`, tags,
`"gradingMethod": "External"`, `externalGradingOptions` with the image, the entrypoint
`/grader/run_prairielearn` and a {PRAIRIELEARN_TIMEOUT_S} s timeout), `question.html` (the
assignment's handout, its reference pictures in `clientFilesQuestion/`, the upload of its two
files and the grader's results) and `tests/` (`assignment`: which assignment the entrypoint grades;
`release_hidden`: below).

The uuids come from the course id {identity}; each question's is the same on every export.

## 3. The topic and the tags

The questions' topic and tags go in your course's `infoCourse.json` ("topics" and "tags";
`infoCourse-additions.json` here holds the entries). Add to "topics":

    {topic_entry}

and to "tags":

    {tag_entries}

(PrairieLearn creates a topic or tag it does not know with a warning; declared, it has its colour and
description.)

## Hidden scenes: the release switch

PrairieLearn shows a question's score to the student at once, so the hidden scenes are secret until
you release them: these questions are {state}. To release, set `tests/release_hidden` to `true` in
each question (or export again with `--release-hidden`), sync, and have PrairieLearn grade the
submissions again: every scene then counts. Before the release the hidden scenes are still graded:
the grading job's log holds the full table, for staff.

## Results

`gradable: false` when the grading machine failed (no OpenGL, the grader's own error, a broken
Python): the attempt costs the student nothing. A compile error is also not gradable (it is the
student's to fix, at no cost).

The job timeout in the questions is {PRAIRIELEARN_TIMEOUT_S} s (PrairieLearn's default is 30 s, its
maximum 600 s): a shader that loops forever in every scene cost 8-12 s (measured on the lecture's
course; budgeted at {WORST_SECONDS_PER_ASSIGNMENT} s) under the scene time limits, a compiler that hangs {DEFAULT_TIMEOUT_S:g} s.

Memory: {memory_words(measured)}. A question grades one assignment, so its peak is at most that of
the whole course graded in one run.
"""


# the fields PrairieLearn's question schema (apps/prairielearn/src/schemas/schemas/infoQuestion.json, "Question
# Info") lists; it allows no other ("additionalProperties": false), at the top level or in externalGradingOptions
DOCUMENTED_INFO_FIELDS = {"comment", "uuid", "type", "title", "topic", "tags", "clientFiles", "clientTemplates",
                          "template", "gradingMethod", "singleVariant", "showCorrectAnswer", "partialCredit", "options",
                          "externalGradingOptions", "dependencies", "workspaceOptions"}
DOCUMENTED_GRADING_OPTIONS = {"comment", "enabled", "image", "entrypoint", "serverFilesCourse", "timeout",
                              "enableNetworking", "environment"}
QUESTION_TYPES = ("Calculation", "MultipleChoice", "Checkbox", "File", "MultipleTrueFalse", "v3")
UUID_PATTERN = re.compile(r"^[0-9a-fA-F]{8}-[0-9a-fA-F]{4}-[0-9a-fA-F]{4}-[0-9a-fA-F]{4}-[0-9a-fA-F]{12}$")


def info_problems(info: dict) -> list[str]:
    """What in a question's ``info.json`` PrairieLearn's question schema does not allow, checked by hand (no
    JSON-schema package is a dependency): only its fields (DOCUMENTED_INFO_FIELDS), the required uuid, type,
    title and topic, each field's type, and externalGradingOptions' own fields with its required image and
    entrypoint; [] when it is valid."""
    problems = [f"unknown field {k!r}" for k in sorted(set(info) - DOCUMENTED_INFO_FIELDS)]
    problems += [f"missing {k!r}" for k in ("uuid", "type", "title", "topic") if k not in info]
    if not isinstance(info.get("uuid"), str) or not UUID_PATTERN.match(info.get("uuid", "")):
        problems.append(f"uuid {info.get('uuid')!r} is not a UUID")
    for key in ("title", "topic"):
        if not isinstance(info.get(key), str) or not info.get(key):
            problems.append(f"{key} must be a non-empty string")
    if info.get("type") not in QUESTION_TYPES:
        problems.append(f"type {info.get('type')!r}")
    if "tags" in info and not (isinstance(info["tags"], list) and all(isinstance(t, str) for t in info["tags"])):
        problems.append("tags must be a list of strings")
    if info.get("gradingMethod", "Internal") not in ("Internal", "External", "Manual"):
        problems.append(f"gradingMethod {info.get('gradingMethod')!r}")
    if not isinstance(info.get("singleVariant", False), bool):
        problems.append("singleVariant must be true or false")
    options = info.get("externalGradingOptions")
    if info.get("gradingMethod") == "External" and not isinstance(options, dict):
        problems.append("an External question needs externalGradingOptions")
    if isinstance(options, dict):
        problems += [f"unknown externalGradingOptions field {k!r}"
                     for k in sorted(set(options) - DOCUMENTED_GRADING_OPTIONS)]
        if not isinstance(options.get("image"), str) or not options.get("image"):
            problems.append("externalGradingOptions.image must name the image")
        if not isinstance(options.get("enabled", True), bool):
            problems.append("externalGradingOptions.enabled must be true or false")
        if not isinstance(options.get("entrypoint"), str) or not options.get("entrypoint"):
            problems.append("externalGradingOptions.entrypoint must name the program to run")
        if not isinstance(options.get("timeout", 1), int) or isinstance(options.get("timeout"), bool):
            problems.append("externalGradingOptions.timeout must be an integer (seconds)")
        if not isinstance(options.get("serverFilesCourse", []), list):
            problems.append("externalGradingOptions.serverFilesCourse must be a list")
        if not isinstance(options.get("enableNetworking", False), bool):
            problems.append("externalGradingOptions.enableNetworking must be true or false")
    return problems


def question_html(title: str, files: tuple, handout: str = "") -> str:
    """The question: the assignment's handout (HTML), the upload of its two files, the grader's results."""
    panel = (f'  <div class="shader-grader-handout mathjax_ignore tex2jax_ignore">\n{handout}  </div>\n'
             if handout else "  <p>The handout lists the scenes and the uniforms the grader sets.</p>\n")
    return f"""<pl-question-panel>
  <p>{title}: upload your vertex shader <code>{files[0]}</code> and your fragment shader
  <code>{files[1]}</code>.</p>
{panel}</pl-question-panel>

<pl-file-upload file-names="{files[0]}, {files[1]}"></pl-file-upload>

<pl-submission-panel>
  <pl-external-grader-results></pl-external-grader-results>
  <pl-file-preview></pl-file-preview>
</pl-submission-panel>
"""


def question_files(name: str, title: str, files: tuple = DEFAULT_FILES, *, course_id: str = "course",
                   image: str | None = None, topic: str = DEFAULT_TOPIC, handout: str = "",
                   client_files: list[tuple[str, bytes]] | None = None,
                   released: bool = False) -> list[tuple[str, bytes, bool]]:
    """A question: its upload asks for the assignment's two files by name (``files``), which the entrypoint
    grades where PrairieLearn puts them (the submission's top: ``check --assignment``); ``handout``: the
    handout as HTML, whose pictures are ``client_files`` ((path under clientFilesQuestion/, bytes))."""
    from .handout_html import escape

    base = f"questions/{name}"
    info = {
        "uuid": question_uuid(course_id, name),
        "title": title,
        "topic": topic,
        "tags": list(TAGS),
        "type": "v3",
        "singleVariant": True,
        "gradingMethod": "External",
        "externalGradingOptions": {
            "enabled": True,
            "image": image or default_image(course_id),
            "entrypoint": "/grader/run_prairielearn",
            "timeout": PRAIRIELEARN_TIMEOUT_S,
        },
    }
    problems = info_problems(info)
    if problems:
        from .errors import ExportError

        raise ExportError(f"{base}/info.json: " + "; ".join(problems))
    out = [(f"{base}/info.json", (json.dumps(info, indent=2) + "\n").encode(), False),
           (f"{base}/question.html", question_html(escape(title), files, handout).encode(), False),
           (f"{base}/tests/assignment", f"{name}\n".encode(), False),
           (f"{base}/tests/release_hidden", b"true\n" if released else b"false\n", False)]
    out += [(f"{base}/clientFilesQuestion/{path}", data, False) for path, data in (client_files or [])]
    return out


def handout_of(course, name: str) -> tuple[str, list[tuple[str, bytes]]]:
    """The assignment's generated handout as HTML for its question, and the reference pictures it shows
    (visible scenes' only: a hidden scene's picture is never copied); ("", []) without a handout."""
    from pathlib import Path

    from ..course.model import variant_names
    from ..refstore import ReferenceStore
    from .handout_html import to_html

    source = course.assignments_dir / f"{name}.md"
    if not source.is_file():
        return "", []
    a = course.load(name)
    store = ReferenceStore(course.images_dir, course.solutions_dir, files=course.shader_files)
    hidden = set()
    for scene in (r for s in a.scenes if s.hidden for r in s.renders):
        for variant in (None, *variant_names(a)):
            entry = store.stored_entry(scene, variant)
            if entry:
                hidden.add((course.images_dir / entry["file"]).resolve())
    images_dir = course.images_dir.resolve()
    pictures: list[tuple[str, bytes]] = []

    def picture(src: str) -> str | None:
        path = (course.assignments_dir / src).resolve()
        if "://" in src or not path.is_file() or path in hidden or images_dir not in path.parents:
            return None
        relative = Path(path).relative_to(images_dir).as_posix()
        if relative not in {p for p, _ in pictures}:
            pictures.append((relative, path.read_bytes()))
        return "{{options.client_files_question_url}}/" + relative

    text = to_html(source.read_text(), picture, skip_sections=("Checking your work",))
    return text, pictures


def prairielearn_questions(course, assignments: list[str], *, course_id: str = "course", image: str | None = None,
                           topic: str = DEFAULT_TOPIC, released: bool = False) -> list[tuple[str, bytes, bool]]:
    files = []
    for name in assignments:
        a = course.load(name)
        handout, pictures = handout_of(course, name)
        files += question_files(name, a.title, a.files, course_id=course_id, image=image, topic=topic,
                                handout=handout, client_files=pictures, released=released)
    return files
