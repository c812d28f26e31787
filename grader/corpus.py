"""The mistake corpus on disk: <course>/corpus/<assignment>/<case>/{shader.vert, shader.frag, case.yaml}
(tests/corpus/ in this repository: grader.course.Course.corpus_dir); the two shaders named as the
assignment's ``files:`` say (shader.vert and shader.frag where it has none), as a submission's are.

One reader for everything that grades it: ``grader calibrate`` (strict: a bad case is an
error naming its file and line), and ``grader bench`` and ``python -m grader.robustness``
(lenient: they use whatever cases can be read and say which they skipped).

``case.yaml`` holds ``description`` (one line), ``expect`` (pass | fail) and, for a mistake,
``family`` (any word: :data:`FAMILIES` is what the shipped corpora use, a suggestion, not a closed
list; a course of its own may say ``vectors``, ``fog`` or ``brdf``) and optionally ``hint``:
the sentence the diagnosis may add to a failing scene's message when a student's render matches this
mistake (grader/diagnosis.py).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from .course.model import DEFAULT_FILES
from .course.yamlcheck import Checker, Map, SceneError, load_yaml, text

FAMILIES: tuple[str, ...] = ("model", "space", "normalisation", "light_kind", "material", "quantisation",
                             "accumulation")
FAMILIES += ("attenuation", "spotlight")  # the attenuation assignment: distance fall-off, spotlight cones
# issue 12, normal and environment maps: the TBN basis; sampling a texture; the reflection and its mix;
# texture also names texture_mapping's and toon_ramp's coordinate, sampling, sRGB and which-map mistakes
FAMILIES += ("tangent_space", "texture", "reflection")
# issue 12, the moving light: a light that does not follow the host from frame to frame (frozen, moved twice)
FAMILIES += ("animation",)
# the pbr assignment: the Cook-Torrance terms (D, G, F and how they combine); the tone map and gamma
FAMILIES += ("brdf", "tone_map")
# FAMILIES is a suggestion (docs/assignments.md lists it): a family is any word, so a course groups its
# mistakes as its lectures do. A word: it heads tables and JSON, so no spaces or punctuation.
FAMILY_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_-]{0,39}$")
EXPECT = ("pass", "fail")


class CorpusError(ValueError):
    """A corpus case that cannot be read; the message names the file (and line)."""


@dataclass(frozen=True)
class Case:
    assignment: str
    name: str
    description: str
    expect: str  # pass | fail
    family: str | None
    hint: str | None
    vertex: bytes
    fragment: bytes
    path: Path

    @property
    def correct(self) -> bool:
        return self.expect == "pass"


def _choice(options):
    def read(c, v, where, line):
        if v not in options:
            c.fail(where, line, f"expected one of {', '.join(options)}, got {v!r}")
        return v
    return read


def _family(c, v, where, line):
    if not isinstance(v, str) or not FAMILY_NAME.match(v):
        c.fail(where, line, f"expected a word (letters, digits, _ or -, starting with a letter, at most 40), "
                            f"got {v!r}; the shipped corpora use {', '.join(FAMILIES)}")
    return v


def load_case(folder: Path, assignment: str, files: tuple = DEFAULT_FILES) -> Case:
    meta = folder / "case.yaml"
    if not meta.is_file():
        raise CorpusError(f"{meta}: missing (every case needs description and expect)")
    try:
        doc = load_yaml(meta)
        c = Checker(meta)
        if not isinstance(doc, Map):  # the loader builds every mapping as a Map
            raise SceneError(f"{meta}:1: expected a mapping")
        c.no_unknown(doc, {"description", "expect", "family", "hint"}, "")
        description = c.get(doc, "description", "", text)
        expect = c.get(doc, "expect", "", _choice(EXPECT))
        family = c.get(doc, "family", "", _family, None)
        hint = c.get(doc, "hint", "", text, None)
        if expect == "fail" and family is None:
            c.fail("family", doc.line, "a mistake (expect: fail) names its family")
        if expect == "pass" and (family or hint):
            c.fail("family", doc.line, "a correct variant (expect: pass) has no family or hint")
    except SceneError as exc:
        raise CorpusError(str(exc)) from None
    sources = []
    for name in files:
        try:
            sources.append((folder / name).read_bytes())
        except OSError as exc:
            raise CorpusError(f"{folder / name}: cannot read ({exc.strerror or exc})") from None
    return Case(assignment, folder.name, description, expect, family, hint, sources[0], sources[1], folder)


def load_corpus(assignment: str, root: Path, files: tuple = DEFAULT_FILES) -> list[Case]:
    """Every case of one assignment, sorted by name; CorpusError when the folder is absent or a case is bad.
    ``files``: the assignment's (vertex, fragment) file names."""
    folder = Path(root) / assignment
    if not folder.is_dir():
        raise CorpusError(f"{folder}: no corpus for assignment {assignment!r}")
    cases = [load_case(d, assignment, files) for d in sorted(folder.iterdir()) if d.is_dir()]
    if not cases:
        raise CorpusError(f"{folder}: no cases")
    return cases


def usable_cases(assignment: str, root: Path, warn=None, files: tuple = DEFAULT_FILES) -> list[Case]:
    """The readable cases of one assignment, sorted by name ([] when it has no corpus);
    ``warn(message)`` hears of each case left out and why."""
    folder = Path(root) / assignment
    if not folder.is_dir():
        return []
    cases = []
    for d in sorted(p for p in folder.iterdir() if p.is_dir()):
        try:
            cases.append(load_case(d, assignment, files))
        except CorpusError as exc:
            if warn is not None:
                warn(str(exc).splitlines()[0])
    return cases


TEMPLATE_FILE = "template.yaml"


@dataclass(frozen=True)
class Template:
    """An assignment's starter template (student_template/<assignment>/) and the hint for a render like it."""

    assignment: str
    hint: str
    vertex: bytes
    fragment: bytes


def load_template(assignment: str, root: Path, templates: Path, files: tuple = DEFAULT_FILES) -> Template | None:
    """``<corpus>/<assignment>/template.yaml`` (its ``hint``) with the template's shaders from ``templates``
    (the course's student_template/); None when either is absent. CorpusError for a file that is there
    but unreadable."""
    meta = Path(root) / assignment / TEMPLATE_FILE
    folder = Path(templates) / assignment
    if not meta.is_file() or not folder.is_dir():
        return None
    try:
        doc = load_yaml(meta)
        c = Checker(meta)
        if not isinstance(doc, dict):
            raise SceneError(f"{meta}:1: expected a mapping")
        c.no_unknown(doc, {"hint"}, "")
        hint = c.get(doc, "hint", "", text)
    except SceneError as exc:
        raise CorpusError(str(exc)) from None
    try:
        return Template(assignment, hint, (folder / files[0]).read_bytes(), (folder / files[1]).read_bytes())
    except OSError as exc:
        raise CorpusError(f"{folder}: cannot read the template ({exc.strerror or exc})") from None
