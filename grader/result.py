"""The result of grading as typed data: a submission, its assignments, their scenes.

Grading builds these objects; every writer (the terminal table, the HTML report,
Gradescope, PrairieLearn, JUnit, the gradebook, ``grader watch``, the student view) reads
their fields. The JSON document (docs/architecture.md, "The result document") is written
by one serialiser, :meth:`SubmissionResult.to_json`, and read back by one reader,
:meth:`SubmissionResult.from_json` (``grader grade`` resumes from ``result.json``, the
document cache stores it), and ``from_json(to_json(x)) == x`` field by field. Nothing parses a
message: a scene's ``message`` is built from its :class:`Reason` list, what it tests and its
:class:`Hint`, and kept as a field only because the document has always carried it; an error's
location is stored beside its text (``located``), never recovered from it.

One vocabulary, here and nowhere else: :class:`Status` (an assignment's), :class:`Ungraded` (a
gradebook row with no grade), :class:`Verdict` (a scene's outcome) and :class:`ReasonKind`, each
value the JSON's string and each with the words every output prints. Statuses are ordered by
severity, as piglit orders its results (framework/status.py): ``Status.worst`` is the status a
gradebook row shows for a student with several assignments. Whether a compared scene passes, earns
partial credit or fails is decided by :class:`grader.rule.Rule` alone; the :class:`Verdict` every
output shows is read off its result in one place, :meth:`SceneResult.verdict`. The student view is
a function, :func:`student_view`.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

from .diagnosed import Hint, Shown, shows_from_json, shows_sentence  # Hint, Shown: also result.Hint, result.Shown
from .numbers import beside

if TYPE_CHECKING:
    from .glsl import Diagnostic


class Status(str, enum.Enum):
    """An assignment's status; the string is the JSON value."""

    PASSED = "passed"
    NOT_SUBMITTED = "not_submitted"
    FAILED = "failed"
    MISSING = "missing"
    COMPILE_ERROR = "compile_error"
    ERROR = "error"
    TIMED_OUT = "timed_out"
    CRASHED = "crashed"

    @property
    def severity(self) -> int:
        return _SEVERITY.index(self)

    @property
    def words(self) -> str:
        """What a person reads for it, the same in every output."""
        return _WORDS[self]

    @property
    def rendered(self) -> bool:
        """The scenes were rendered and compared (passed or failed), not stopped before."""
        return self in (Status.PASSED, Status.FAILED)

    @property
    def infrastructure(self) -> bool:
        """The grading machine's failure (no OpenGL, the grader's own error): never the student's grade."""
        return self is Status.ERROR

    @property
    def student_words(self) -> str:
        """The words said of a student over all their assignments (``grader grade``'s summary): a
        student whose worst status is not_submitted submitted some assignments, not all."""
        return "incomplete (not everything submitted)" if self is Status.NOT_SUBMITTED else self.words

    @classmethod
    def worst(cls, statuses: Iterable[Status]) -> "Status":
        return max(statuses, key=lambda s: s.severity, default=cls.PASSED)


_SEVERITY = [Status.PASSED, Status.NOT_SUBMITTED, Status.FAILED, Status.MISSING, Status.COMPILE_ERROR, Status.ERROR,
             Status.TIMED_OUT, Status.CRASHED]
_WORDS = {Status.PASSED: "passed", Status.NOT_SUBMITTED: "not submitted", Status.FAILED: "failed",
          Status.MISSING: "missing files", Status.COMPILE_ERROR: "compile error", Status.ERROR: "grader error",
          Status.TIMED_OUT: "timed out", Status.CRASHED: "crashed"}


class Ungraded(str, enum.Enum):
    """A gradebook row with no grade at all (``grader grade``'s ``status`` column where no
    :class:`Status` applies); the string is the CSV's value."""

    UNUSABLE = "unusable"  # the student's folder held nothing gradable (a file, a link, no assignment folder)
    NOT_GRADED = "not_graded"  # not graded yet (a worker that did not start, the grader's own error): rerun

    @property
    def words(self) -> str:
        return {Ungraded.UNUSABLE: "unusable folder", Ungraded.NOT_GRADED: "not graded"}[self]

    @property
    def student_words(self) -> str:
        return self.words


class Verdict(str, enum.Enum):
    """One scene's outcome, as every output shows it (decided by :meth:`SceneResult.verdict`)."""

    PASS = "pass"
    PARTIAL = "partial"  # failed, with partial credit
    FAIL = "fail"
    TIMED_OUT = "timed_out"  # this scene's render overran its limit
    NOT_RENDERED = "not_rendered"  # the assignment stopped before rendering (compile error, crash, missing)
    NOT_GRADED = "not_graded"  # this run had no usable reference for it
    PENDING = "pending"  # a hidden scene in the student view: graded after the deadline

    @property
    def words(self) -> str:
        """The short word (the terminal table's verdict column)."""
        return _VERDICT_WORDS[self][0]

    @property
    def label(self) -> str:
        """The long words (the HTML report's badge)."""
        return _VERDICT_WORDS[self][1]

    @property
    def outcome(self) -> str | None:
        """The test status a platform's file gives the scene (PrairieLearn's ``tests[].status``), or
        None where nothing was rendered: the assignment's status (compile_error, missing, ...) says why."""
        return _VERDICT_WORDS[self][2]


# what each output calls a verdict, in one place: (terminal, report, platform test status). A scene that
# was not rendered failed, in words; its assignment's errors say why.
_VERDICT_WORDS: dict[Verdict, tuple[str, str, str | None]] = {
    Verdict.PASS: ("pass", "passed", Status.PASSED.value),
    Verdict.PARTIAL: ("partial", "partial credit", Verdict.PARTIAL.value),
    Verdict.FAIL: ("fail", "failed", Status.FAILED.value),
    Verdict.TIMED_OUT: ("timed out", "timed out", Verdict.TIMED_OUT.value),
    Verdict.NOT_RENDERED: ("fail", "failed", None),
    Verdict.NOT_GRADED: ("not graded", "not graded", Verdict.NOT_GRADED.value),
    Verdict.PENDING: ("after the deadline", "after the deadline", "hidden"),
}


class ReasonKind(str, enum.Enum):
    """What a :class:`Reason` says; the string is the JSON value (``reasons[].kind``)."""

    MATCH = "match"  # passed
    GATE = "gate"  # failing fraction over the limit
    SSIM = "ssim"  # below the floor
    NONFINITE = "nonfinite"  # NaN/Inf pixels
    PARTIAL = "partial"  # partial credit
    FRAMES = "frames"  # an animation's failing frames
    NOT_RENDERED = "not_rendered"  # the assignment stopped before rendering
    NOT_SUBMITTED = "not_submitted"
    NO_REFERENCE = "no_reference"  # this run has no reference for the scene (a student bundle's hidden scene)
    UNUSABLE_REFERENCE = "unusable_reference"  # the stored reference is broken: the instructor's to fix
    TIMED_OUT = "timed_out"  # the scene's render overran its limit
    WITHHELD = "withheld"  # a hidden scene in the student view
    MESSAGE = "message"  # read from a document written before reasons were data: its message's words


# --------------------------------------------------------------------------- reasons and hints

@dataclass(frozen=True)
class Reason:
    """Why a scene is where it is: a :class:`ReasonKind`, the numbers, and the sentence a person reads."""

    kind: ReasonKind
    text: str
    value: float | None = None
    limit: float | None = None

    def to_json(self) -> dict[str, Any]:
        return {"kind": self.kind.value, "value": self.value, "limit": self.limit, "text": self.text}

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "Reason":
        return cls(ReasonKind(d["kind"]), d.get("text", ""), d.get("value"), d.get("limit"))

    # the sentences, in one place
    @classmethod
    def gate(cls, fraction: float, limit: float) -> "Reason":
        shown, allowed = beside(fraction, limit, 1, 100)
        return cls(ReasonKind.GATE, f"{shown} % of the object's pixels differ from the reference (allowed {allowed} %)",
                   fraction, limit)

    @classmethod
    def ssim(cls, value: float, floor: float) -> "Reason":
        shown, limit = beside(value, floor, 3)
        return cls(ReasonKind.SSIM, f"SSIM {shown} is below {limit}", value, floor)

    @classmethod
    def match(cls, ssim: float, fraction: float) -> "Reason":
        return cls(ReasonKind.MATCH, f"matches the reference (SSIM {ssim:.4f}, {100 * fraction:.2f} % of pixels "
                                     f"outside tolerance)", fraction)

    @classmethod
    def nonfinite(cls, pixels: int) -> "Reason":
        return cls(ReasonKind.NONFINITE, f"{pixels} pixel{'s' if pixels != 1 else ''} of the render are NaN or "
                                         f"Inf (undefined maths, e.g. pow() of a negative base or normalize() of a "
                                         f"zero vector)", float(pixels), 0.0)

    @classmethod
    def partial(cls, fraction: float) -> "Reason":
        return cls(ReasonKind.PARTIAL, f"close: {fraction:.0%} of the points", fraction)

    @classmethod
    def frames(cls, failing: Sequence[int], total: int, at_least: int | None = None) -> "Reason":
        """An animation's failing frames (their indices) of ``total``; ``at_least`` must pass (None: all)."""
        need = "all" if at_least is None else f"at least {at_least}"
        return cls(ReasonKind.FRAMES, f"frame{'s' if len(failing) != 1 else ''} {', '.join(str(k) for k in failing)} of "
                             f"{total} fail ({need} must pass)", float(len(failing)), float(total))


@dataclass(frozen=True)
class Limits:
    """The scene's pass rule as data, so a reader prints numbers beside the limits they met."""

    max_failing_fraction: float
    min_ssim: float
    partial_max_failing_fraction: float | None = None

    def to_json(self) -> dict[str, Any]:
        return {"max_failing_fraction": self.max_failing_fraction, "min_ssim": self.min_ssim,
                "partial_max_failing_fraction": self.partial_max_failing_fraction}

    @classmethod
    def from_json(cls, d: dict[str, Any] | None) -> "Limits | None":
        if d is None:
            return None
        return cls(d["max_failing_fraction"], d["min_ssim"], d.get("partial_max_failing_fraction"))


@dataclass(frozen=True)
class FrameResult:
    """One frame of an animated scene."""

    index: int
    passed: bool
    ssim: float | None
    failing_fraction: float | None
    nonfinite_pixels: int | None = 0

    def to_json(self) -> dict[str, Any]:
        return {"index": self.index, "passed": self.passed, "ssim": self.ssim,
                "failing_fraction": self.failing_fraction, "nonfinite_pixels": self.nonfinite_pixels}

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "FrameResult":
        return cls(d["index"], d["passed"], d.get("ssim"), d.get("failing_fraction"), d.get("nonfinite_pixels"))


@dataclass(frozen=True)
class TimeLimit:
    """A scene whose render overran its limit (grader/pacing.py): the limit, the reference solution's
    time it followed from (None: not measured), and how many renders overran (2: retried in a fresh
    worker). Kept at the precision the document writes (0.1 ms, 1 µs), so reading it back gives it again."""

    limit_s: float
    reference_s: float | None
    tries: int

    def __post_init__(self) -> None:
        object.__setattr__(self, "limit_s", round(self.limit_s, 4))
        if self.reference_s is not None:
            object.__setattr__(self, "reference_s", round(self.reference_s, 6))


@dataclass(frozen=True)
class Message:
    """An error or warning: the text the document lists, and where it is when it is on a student's line."""

    text: str
    file: str | None = None
    line: int | None = None
    column: int | None = None
    severity: str = "error"
    message: str = ""  # the text without its location

    @classmethod
    def of(cls, item: Message | Diagnostic) -> "Message":
        """From a grader.glsl.Diagnostic (located or not); a Message is kept as it is. A plain sentence
        is :meth:`error` or :meth:`warning`: a ``str`` here is a type error, not a guess."""
        if isinstance(item, Message):
            return item
        return cls(str(item), item.file, item.line, item.column, item.severity, item.message)

    @classmethod
    def error(cls, text: str) -> "Message":
        """A plain sentence, an error: on no line."""
        return cls(text, severity="error", message=text)

    @classmethod
    def warning(cls, text: str) -> "Message":
        """A plain sentence, a warning: on no line."""
        return cls(text, severity="warning", message=text)

    @property
    def where(self) -> str | None:
        """file:line:column (the form editors jump to), or None when not on a line."""
        if not self.line:
            return None
        return ":".join(str(x) for x in (self.file or "?", self.line, self.column) if x)

    def __str__(self) -> str:
        return self.text


def _located(messages: list[Message], severity: str) -> list[dict[str, Any] | None] | None:
    """The document's side of a list of messages beyond their texts: for each, None when it is a plain
    sentence (``Message.error``/``Message.warning``), else its located fields; None when all are plain."""
    out: list[dict[str, Any] | None] = [
        None if m == Message(m.text, severity=severity, message=m.text) else
        {"file": m.file, "line": m.line, "column": m.column, "severity": m.severity, "message": m.message}
        for m in messages]
    return out if any(x is not None for x in out) else None


def _messages(texts: list[str], located: list[dict[str, Any] | None] | None, severity: str) -> list[Message]:
    """The reader's side: each text with its located fields (``located``, parallel to ``texts``), or a
    plain sentence. Nothing is matched by text: a document without ``located`` has plain sentences."""
    found = located if located is not None and len(located) == len(texts) else [None] * len(texts)
    return [Message(text, f.get("file"), f.get("line"), f.get("column"), f.get("severity", severity),
                    f.get("message", "")) if f else Message(text, severity=severity, message=text)
            for text, f in zip(texts, found)]


# --------------------------------------------------------------------------- scenes

STALE_REFERENCE_NOTE = ("Note: the stored reference image is out of date (the scene or the solution changed since "
                        "'grader reference build'), so this scene was graded against the solution rendered now.")


@dataclass
class SceneResult:
    name: str
    max_points: float
    resolution: tuple[int, int] | None  # (width, height); None: withheld
    tests: str | None = ""  # None: withheld
    hidden: bool = False
    passed: bool | None = False  # None: withheld (a hidden scene in the student view)
    points: float | None = 0.0
    ssim: float | None = None
    failing_fraction: float | None = None
    nonfinite_pixels: int | None = None
    reasons: list[Reason] = field(default_factory=list)
    hint: Hint | None = None
    limits: Limits | None = None
    graded: bool = True  # False: no usable reference in this run
    time_limit: TimeLimit | None = None  # set when this scene's render timed out
    frames: list[FrameResult] = field(default_factory=list)  # of an animated scene
    variant: str | None = None  # which accepted reference matched (an assignment with several)
    # no current reference image is stored for the scene (the YAML or the solution changed since
    # 'grader reference build'): it was graded against the solution rendered in this run
    stale_reference: bool = False
    # a failing scene no known mistake matches (no hint): what its render shows, measured (possibly
    # nothing said with confidence); None where no diagnosis was made (passed, hinted, not rendered)
    shows: list[Shown] | None = None

    @property
    def rendered(self) -> bool:
        return self.ssim is not None

    @property
    def timed_out(self) -> bool:
        return self.time_limit is not None

    def verdict(self, status: Status) -> Verdict:
        """The scene's outcome; ``status`` is its assignment's (a compile error stops every scene)."""
        if self.passed is None:
            return Verdict.PENDING
        if not self.graded:
            return Verdict.NOT_GRADED
        if self.timed_out:
            return Verdict.TIMED_OUT
        if self.passed:
            return Verdict.PASS
        if not self.rendered and not status.rendered:
            return Verdict.NOT_RENDERED
        return Verdict.PARTIAL if (self.points or 0) > 0 else Verdict.FAIL

    @property
    def reason_text(self) -> str:
        """The reasons alone, as one sentence (what the report shows above the scene's own texts)."""
        return "; ".join(r.text for r in self.reasons)

    @property
    def message(self) -> str:
        """The document's message: the reasons, what the scene tests (when it failed), the hint."""
        text = self.reason_text
        if self.rendered and self.passed is False:
            if self.hint is None and self.shows is not None:  # said before the description: never a silent miss
                text += ". " + shows_sentence(self.shows)[:-1]
            text += f". This scene tests: {self.tests}" if self.tests else "."
        if self.hint is not None:
            text += " " + self.hint.sentence
        if self.stale_reference:
            text += " " + STALE_REFERENCE_NOTE
        return text

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"name": self.name, "passed": self.passed, "ssim": self.ssim, "points": self.points,
             "max_points": self.max_points, "resolution": None if self.resolution is None else list(self.resolution),
             "message": self.message,
             "failing_fraction": self.failing_fraction, "nonfinite_pixels": self.nonfinite_pixels,
             "tests": self.tests, "hidden": self.hidden, "hint": self.hint.to_json() if self.hint else None,
             "limits": self.limits.to_json() if self.limits else None}
        if not self.graded:
            d["graded"] = False
        if self.time_limit is not None:
            d.update(timed_out=True, time_limit_s=self.time_limit.limit_s,
                     reference_seconds=self.time_limit.reference_s, time_limit_tries=self.time_limit.tries)
        if self.frames:
            d["frames"] = [f.to_json() for f in self.frames]
        if self.variant is not None:
            d["variant"] = self.variant
        if self.stale_reference:
            d["stale_reference"] = True
        if self.shows is not None:
            d["shows"] = [s.to_json() for s in self.shows]
        d["reasons"] = [r.to_json() for r in self.reasons]
        return d

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "SceneResult":
        time_limit = None
        if d.get("timed_out"):  # a document from before time_limit_tries: one try
            time_limit = TimeLimit(d.get("time_limit_s") or 0.0, d.get("reference_seconds"),
                                   d.get("time_limit_tries", 1))
        reasons = [Reason.from_json(r) for r in d.get("reasons", [])]
        if "reasons" not in d and d.get("message"):  # a document from before reasons were data: keep its words
            reasons = [Reason(ReasonKind.MESSAGE, d["message"].split(". This scene tests:")[0])]
        resolution = d.get("resolution")
        return cls(name=d["name"], max_points=d["max_points"],
                   resolution=None if resolution is None else tuple(resolution),
                   tests=d.get("tests", ""), hidden=bool(d.get("hidden")), passed=d.get("passed"),
                   points=d.get("points"), ssim=d.get("ssim"), failing_fraction=d.get("failing_fraction"),
                   nonfinite_pixels=d.get("nonfinite_pixels"), reasons=reasons, hint=Hint.from_json(d.get("hint")),
                   limits=Limits.from_json(d.get("limits")), graded=d.get("graded", True), time_limit=time_limit,
                   frames=[FrameResult.from_json(f) for f in d.get("frames", [])], variant=d.get("variant"),
                   stale_reference=bool(d.get("stale_reference")), shows=shows_from_json(d.get("shows")))


# --------------------------------------------------------------------------- assignments

@dataclass
class AssignmentResult:
    name: str
    status: Status
    max_score: float
    scenes: list[SceneResult] = field(default_factory=list)
    errors: list[Message] = field(default_factory=list)
    warnings: list[Message] = field(default_factory=list)
    diagnostics: list[dict[str, Any]] = field(default_factory=list)  # file, line, column, severity, message
    timings: dict[str, float] | None = None  # seconds: build, render, compare, total
    seconds: float | None = None  # the job's wall time, as the parent saw it
    stage: str | None = None  # where a crashed or hung job stopped
    hidden_scenes: int | None = None  # the student view: how many scenes are graded after the deadline

    @property
    def score(self) -> float:
        """The sum of its scenes' points (a withheld scene's are None: the student view's score is the
        visible scenes')."""
        return round(float(sum(s.points or 0.0 for s in self.scenes)), 6)

    @property
    def passed(self) -> bool:
        return self.status is Status.PASSED

    def scene(self, name: str) -> SceneResult:
        for s in self.scenes:
            if s.name == name:
                return s
        raise KeyError(name)

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"name": self.name, "passed": self.passed, "status": self.status.value, "score": self.score,
             "max_score": float(self.max_score), "errors": [str(e) for e in self.errors],
             "warnings": [str(w) for w in self.warnings], "diagnostics": list(self.diagnostics),
             "scenes": [s.to_json() for s in self.scenes]}
        if self.timings is not None:
            d["timings"] = dict(self.timings)
        if self.seconds is not None:
            d["seconds"] = self.seconds
        if self.stage is not None:
            d["stage"] = self.stage
        if self.hidden_scenes is not None:
            d["hidden_scenes"] = self.hidden_scenes
        errors, warnings = _located(self.errors, "error"), _located(self.warnings, "warning")
        if errors is not None or warnings is not None:
            d["located"] = {"errors": errors, "warnings": warnings}
        return d

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "AssignmentResult":
        status = Status(d.get("status") or (Status.PASSED if d.get("passed") else Status.FAILED))
        located = d.get("located") or {}
        return cls(name=d["name"], status=status, max_score=d.get("max_score", 0.0),
                   scenes=[SceneResult.from_json(s) for s in d.get("scenes", [])],
                   errors=_messages(d.get("errors", []), located.get("errors"), "error"),
                   warnings=_messages(d.get("warnings", []), located.get("warnings"), "warning"),
                   diagnostics=list(d.get("diagnostics", [])), timings=d.get("timings"), seconds=d.get("seconds"),
                   stage=d.get("stage"), hidden_scenes=d.get("hidden_scenes"))


# --------------------------------------------------------------------------- submissions

@dataclass
class SubmissionResult:
    grader_version: str
    renderer: str = ""
    python: str = ""
    assignments: list[AssignmentResult] = field(default_factory=list)
    errors: list[Message] = field(default_factory=list)  # nothing could be graded: why
    infrastructure_error: dict[str, str] | None = None  # {kind, message}: the grading machine's failure
    view: str | None = None  # "student" in the student view
    watch: dict[str, Any] | None = None  # grader watch: {run, changed, graded}
    student: str | None = None  # grader grade: the student's id
    content_hash: str | None = None  # grader grade: what decides whether the result is current

    @property
    def score(self) -> float:
        return sum(a.score for a in self.assignments)

    @property
    def max_score(self) -> float:
        return sum(a.max_score for a in self.assignments)

    @property
    def status(self) -> Status:
        return Status.worst(a.status for a in self.assignments)

    def assignment(self, name: str) -> AssignmentResult:
        for a in self.assignments:
            if a.name == name:
                return a
        raise KeyError(name)

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"grader_version": self.grader_version, "renderer": self.renderer, "python": self.python,
             "assignments": [a.to_json() for a in self.assignments]}
        if self.errors:
            d["errors"] = [str(e) for e in self.errors]
        if self.infrastructure_error is not None:
            d["infrastructure_error"] = dict(self.infrastructure_error)
        if self.view is not None:
            d["view"] = self.view
        if self.watch is not None:
            d["watch"] = dict(self.watch)
        if self.student is not None:
            d["student"] = self.student
        if self.content_hash is not None:
            d["content_hash"] = self.content_hash
        errors = _located(self.errors, "error")
        if errors is not None:
            d["located"] = {"errors": errors}
        return d

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "SubmissionResult":
        return cls(grader_version=d.get("grader_version", ""), renderer=d.get("renderer", ""),
                   python=d.get("python", ""), assignments=[AssignmentResult.from_json(a) for a in
                                                           d.get("assignments", [])],
                   errors=_messages(d.get("errors", []), (d.get("located") or {}).get("errors"), "error"),
                   infrastructure_error=d.get("infrastructure_error"), view=d.get("view"), watch=d.get("watch"),
                   student=d.get("student"), content_hash=d.get("content_hash"))


# --------------------------------------------------------------------------- the student view

HIDDEN_PENDING = "hidden scene: graded after the deadline"
HIDDEN_NOTE = "hidden scenes are graded after the deadline"


def student_view(result: SubmissionResult) -> SubmissionResult:
    """The result as a student may see it before the deadline: hidden scenes reduced to their name and
    points available (their points, values and reasons withheld), and every assignment's status and
    ``max_score`` over its visible scenes only (with ``hidden_scenes``: how many are graded later), so
    no total gives them away. Its ``score`` is, as always, the sum of its scenes' points: the visible
    scenes', a withheld scene having none."""
    out = replace(result, assignments=[], view="student")
    for a in result.assignments:
        hidden = [s for s in a.scenes if s.hidden]
        if not hidden:
            out.assignments.append(replace(a, scenes=list(a.scenes)))
            continue
        visible = [s for s in a.scenes if not s.hidden]
        scenes = [replace(s, passed=None, points=None, ssim=None, failing_fraction=None, nonfinite_pixels=None,
                          tests=None, resolution=None, reasons=[Reason(ReasonKind.WITHHELD, HIDDEN_PENDING)],
                          hint=None, time_limit=None, frames=[], variant=None, stale_reference=False, shows=None)
                  if s.hidden else s for s in a.scenes]
        status = a.status
        if status.rendered:
            graded = [s for s in visible if s.graded]
            status = Status.PASSED if graded and all(s.passed for s in graded) else Status.FAILED
        out.assignments.append(replace(a, scenes=scenes, status=status, hidden_scenes=len(hidden),
                                       max_score=float(sum(s.max_points for s in visible))))
    return out
