"""Every error and warning a result carries is a Message, however it got there (no GL needed).

A sentence appended after construction stayed a str while result.py converted only in
__post_init__, and the writers, which read .where and .text, crashed: grader check on a scene
that overran its time limit, for one (the tests that read the result back from its JSON never saw
it). mypy now reports such an append (make test); these keep the two paths it was found on honest.
"""

from __future__ import annotations

import io

from conftest import COURSE
from grader.pacing import Attempts, _stubs, assemble
from grader.result import Message, SubmissionResult
from grader.terminal import error_lines, print_table


def _timed_out_first_scene(limit_s: float, reference_s: float, tries: int = 2):
    """blinn_phong assembled as the parent assembles it when its first scene overran its limit."""
    assignment = COURSE.load("blinn_phong")
    stubs = _stubs(assignment)
    attempts = Attempts()
    attempts.timed_out[stubs[0].name] = ({"limit_s": limit_s, "reference_s": reference_s}, tries)
    return assemble(assignment, None, attempts, stubs)


def test_a_timed_out_scene_is_a_message_the_table_prints():
    result = _timed_out_first_scene(1.0, 0.01)
    assert result.errors and all(isinstance(m, Message) for m in result.errors + result.warnings)
    assert [kind for kind, _ in error_lines(result)] == ["error"]
    buf = io.StringIO()
    print_table(SubmissionResult("v", "r", assignments=[result]), buf)  # as grader check does, not read back
    assert buf.getvalue().count("did not finish rendering") == 1


def test_a_submissions_errors_are_messages_and_their_json_is_unchanged():
    doc = {"grader_version": "v", "renderer": "", "python": "", "assignments": [], "errors": ["no folder"]}
    result = SubmissionResult.from_json(doc)
    assert result.errors == [Message.error("no folder")]
    assert result.to_json() == doc


# --------------------------------------------------------------------------- the round trip, field by field

def assert_same(got, want, where="result"):
    """``got`` equals ``want`` field by field, with the same types (a tuple stays a tuple, an enum an
    enum), naming the first field that differs."""
    import dataclasses

    assert type(got) is type(want), f"{where}: {type(got).__name__} != {type(want).__name__}"
    if dataclasses.is_dataclass(want):
        for f in dataclasses.fields(want):
            assert_same(getattr(got, f.name), getattr(want, f.name), f"{where}.{f.name}")
    elif isinstance(want, (list, tuple)):
        assert len(got) == len(want), f"{where}: {len(got)} items != {len(want)}"
        for i, (g, w) in enumerate(zip(got, want)):
            assert_same(g, w, f"{where}[{i}]")
    elif isinstance(want, dict):
        assert got.keys() == want.keys(), f"{where}: keys {sorted(got)} != {sorted(want)}"
        for k in want:
            assert_same(got[k], want[k], f"{where}[{k!r}]")
    else:
        assert got == want, f"{where}: {got!r} != {want!r}"


def read_back(result):
    """Through the JSON text, as result.json and the document cache keep it."""
    import json

    return type(result).from_json(json.loads(json.dumps(result.to_json())))


def rich_result():
    """One of everything a document carries: a timed-out scene (retried), located compile errors and
    portability warnings, an animation's frames, a variant, hints, partial credit, a stale reference,
    hidden scenes, a scene with no reference, every status."""
    from grader.glsl import Diagnostic
    from grader.result import (AssignmentResult, FrameResult, Hint, Limits, Reason, ReasonKind, SceneResult,
                               Shown, Status, TimeLimit)

    limits = Limits(0.01, 0.9, 0.04)
    hint = Hint("mistake", "world_space_light", "looks like the light was left in world space", 0.004, 0.21)

    def scene(name, **kw):
        return SceneResult(name=name, max_points=kw.pop("max_points", 2.0), resolution=(256, 192),
                           tests=f"what {name} tests", limits=limits, **kw)

    graded = AssignmentResult("blinn_phong", Status.TIMED_OUT, 11.0, [
        scene("passing", passed=True, points=2.0, ssim=1.0, failing_fraction=0.0, nonfinite_pixels=0,
              reasons=[Reason.match(1.0, 0.0)]),
        scene("partial", points=1.0, ssim=0.951234, failing_fraction=0.023, nonfinite_pixels=0, hint=hint,
              reasons=[Reason.gate(0.023, 0.01), Reason.partial(0.5)], stale_reference=True),
        scene("variant", passed=True, points=1.0, max_points=1.0, ssim=0.999, failing_fraction=0.0,
              nonfinite_pixels=0, reasons=[Reason.match(0.999, 0.0)], variant="gated_specular"),
        scene("animated", ssim=0.8, failing_fraction=0.3, nonfinite_pixels=3,
              frames=[FrameResult(0, True, 1.0, 0.0, 0), FrameResult(1, False, 0.8, 0.3, 3)],
              reasons=[Reason(ReasonKind.FRAMES, "frame 1 of 2 fails (all must pass)", 1.0, 2.0),
                       Reason.nonfinite(3), Reason.ssim(0.8, 0.9)]),
        scene("slow", time_limit=TimeLimit(0.73125, 0.0073125, 2),
              reasons=[Reason(ReasonKind.TIMED_OUT, "did not finish rendering (tried twice)", 0.73125, 0.0073125)]),
        scene("hidden_scene", hidden=True, points=0.0, ssim=0.5, failing_fraction=0.6, nonfinite_pixels=0,
              max_points=1.0, reasons=[Reason.gate(0.6, 0.01)], hint=hint),
        scene("unmatched", ssim=0.7, failing_fraction=0.4, nonfinite_pixels=0, reasons=[Reason.gate(0.4, 0.01)],
              shows=[Shown("too_dark", "ambient", 0.0, 0.1843), Shown("too_large", "highlight", 950.0, 212.0),
                     Shown("wrong_hue", "diffuse", 0.1105, 0.0, (0.61, 0.4, 0.2), (0.3, 0.45, 0.62))]),
        scene("unmatched_unclear", ssim=0.8, failing_fraction=0.2, nonfinite_pixels=0,
              reasons=[Reason.gate(0.2, 0.01)], shows=[]),
        scene("hidden_unmatched", hidden=True, ssim=0.8, failing_fraction=0.2, nonfinite_pixels=0, max_points=1.0,
              reasons=[Reason.gate(0.2, 0.01)], shows=[Shown("moved", "highlight", 14.0, 6.5)]),
        scene("no_reference", graded=False, max_points=1.0,
              reasons=[Reason(ReasonKind.NO_REFERENCE, "no reference image for it here")]),
    ], errors=[Message.error("scene slow did not finish rendering within its time limit")],
        warnings=[Message.of(Diagnostic("blinn_phong/shader.frag", 12, "warning", "'texture2D' is deprecated", 7)),
                  Message.warning("scene variant: the accepted variant other was not compared")],
        diagnostics=[{"file": "blinn_phong/shader.frag", "line": 12, "column": 7, "severity": "warning",
                      "message": "'texture2D' is deprecated"}],
        timings={"build": 0.01, "render": 0.2, "compare": 0.05, "total": 0.3}, seconds=1.234)
    located = [Diagnostic("phong/shader.frag", 9, "error", "syntax error, unexpected '}'", 1),
               Diagnostic("phong/shader.frag", None, "error", "link failed"),
               Diagnostic("phong/shader.vert", 3, "warning", "listed as an error: the driver named none")]
    compile_error = AssignmentResult("phong", Status.COMPILE_ERROR, 4.0,
                                     [scene("rotated", reasons=[Reason(ReasonKind.NOT_RENDERED, "not rendered")]),
                                      scene("hidden_too", hidden=True, max_points=2.0,
                                            reasons=[Reason(ReasonKind.NOT_RENDERED, "not rendered")])],
                                     errors=[Message.of(d) for d in located],
                                     warnings=[Message.of(Diagnostic("phong/shader.frag", 2, "warning",
                                                                     "non-ASCII character in a comment", 4))],
                                     diagnostics=[d.to_json() for d in located], stage="compiling")
    others = [AssignmentResult(name, status, 1.0, [scene("only", max_points=1.0, reasons=[Reason(kind, why)])],
                               errors=[Message.error(why)], stage="rendering scene only" if kill else None,
                               seconds=0.5)
              for name, status, kind, why, kill in [
                  ("cel", Status.NOT_SUBMITTED, ReasonKind.NOT_SUBMITTED, "not submitted", False),
                  ("multi_light", Status.CRASHED, ReasonKind.NOT_RENDERED, "the renderer crashed", True),
                  ("attenuation", Status.MISSING, ReasonKind.NOT_RENDERED, "shader.frag: missing", False),
                  ("toon_ramp", Status.ERROR, ReasonKind.UNUSABLE_REFERENCE, "the stored reference is NaN", False)]]
    return SubmissionResult("1.2.3", "llvmpipe", "3.10.12", [graded, compile_error, *others],
                            watch={"run": 3, "changed": ["blinn_phong/shader.frag"], "graded": ["blinn_phong"]},
                            student="alice", content_hash="ab" * 32)


def test_the_round_trip_is_lossless_field_by_field():
    result = rich_result()
    assert_same(read_back(result), result)
    for a in result.assignments:
        assert_same(read_back(a), a, a.name)
        for s in a.scenes:
            assert_same(read_back(s), s, f"{a.name}/{s.name}")


def test_the_student_views_round_trip_is_lossless():
    from grader.result import student_view

    view = student_view(rich_result())
    assert view.assignments[0].scenes[5].tests is None  # withheld, not ""
    assert_same(read_back(view), view, "view")


def test_no_known_mistake_is_said_before_the_description_with_what_the_render_shows():
    from grader.result import SceneResult, student_view

    scenes = {s.name: s for s in rich_result().assignments[0].scenes}
    message = scenes["unmatched"].message
    assert message.startswith("40.0 % of the object's pixels differ from the reference (allowed 1.0 %). No known "
                              "mistake matches this render; it shows: the unlit side is too dark (-100 % luminance); "
                              "the highlight is too large (4.5 times the reference's area); the lit area has the wrong "
                              "hue (about (0.61, 0.40, 0.20) where the reference has (0.30, 0.45, 0.62)). This scene "
                              "tests: what unmatched tests"), message
    assert scenes["unmatched_unclear"].message == ("20.0 % of the object's pixels differ from the reference (allowed "
                                                   "1.0 %). No known mistake matches this render. This scene tests: "
                                                   "what unmatched_unclear tests")
    # a hinted scene and a document from before (no "shows") say nothing of the kind
    assert "No known mistake" not in scenes["partial"].message
    old = scenes["unmatched"].to_json()
    del old["shows"]
    assert SceneResult.from_json(old).shows is None and "No known mistake" not in SceneResult.from_json(old).message
    # a hidden scene's measurements are withheld with the rest of it
    hidden = next(s for s in student_view(rich_result()).assignments[0].scenes if s.name == "hidden_unmatched")
    assert hidden.shows is None and "shows" not in hidden.to_json()
    # entries that are not measurements (hand-edited, another version) are left out, never a traceback
    broken = dict(scenes["unmatched"].to_json(), shows=[{"kind": "purple", "region": "diffuse", "value": 1,
                                                          "reference": 0}, {"kind": "moved"}, 7,
                                                         {"kind": "moved", "region": "highlight", "value": "x",
                                                          "reference": 1.0}])
    assert SceneResult.from_json(broken).shows == []
    assert SceneResult.from_json(dict(broken, shows="nonsense")).shows == []


def test_a_failed_submission_and_an_infrastructure_error_read_back():
    from grader.result import Message as M

    nothing = SubmissionResult("v", errors=[M.error("no folder"), M("located: here", "f", 3, None, "error", "here")])
    assert_same(read_back(nothing), nothing)
    broken = SubmissionResult("v", infrastructure_error={"kind": "no_opengl", "message": "no EGL"})
    assert_same(read_back(broken), broken)


def test_a_timed_out_scenes_tries_survive_the_document():
    result = _timed_out_first_scene(0.987654321, 0.00987654321)
    doc = result.to_json()["scenes"][0]
    assert (doc["timed_out"], doc["time_limit_s"], doc["reference_seconds"], doc["time_limit_tries"]) == \
        (True, 0.9877, 0.009877, 2)
    assert_same(read_back(result), result)
    assert read_back(result).scenes[0].time_limit.tries == 2


def test_locations_are_stored_never_matched_from_the_text():
    """Two errors with the same text, one located: each gets back what it had (matching by text gave
    the second the first's location)."""
    from grader.result import AssignmentResult, Status

    text = "shader.frag:3: error"
    a = AssignmentResult("x", Status.COMPILE_ERROR, 1.0, errors=[Message(text, "shader.frag", 3, 5, "error", "error"),
                                                                 Message.error(text)])
    doc = a.to_json()
    assert doc["errors"] == [text, text]  # the documented field is unchanged
    assert doc["located"] == {"errors": [{"file": "shader.frag", "line": 3, "column": 5, "severity": "error",
                                          "message": "error"}, None], "warnings": None}
    assert_same(read_back(a), a)
    plain = AssignmentResult("x", Status.FAILED, 1.0, errors=[Message.error("plain")])
    assert "located" not in plain.to_json()  # nothing to add: the document is as it was


# --------------------------------------------------------------------------- one vocabulary

def test_the_vocabularies_json_values_are_the_documented_ones():
    from grader.result import ReasonKind, Status, Ungraded, Verdict

    assert [s.value for s in Status] == ["passed", "not_submitted", "failed", "missing", "compile_error", "error",
                                         "timed_out", "crashed"]
    assert [u.value for u in Ungraded] == ["unusable", "not_graded"]
    assert [v.value for v in Verdict] == ["pass", "partial", "fail", "timed_out", "not_rendered", "not_graded",
                                          "pending"]
    assert {k.value for k in ReasonKind} == {"match", "gate", "ssim", "nonfinite", "partial", "frames",
                                             "not_rendered", "not_submitted", "no_reference", "unusable_reference",
                                             "timed_out", "withheld", "message"}
    for v in Verdict:  # every output has its word for every verdict
        assert v.words and v.label and (v.outcome or v is Verdict.NOT_RENDERED)
    assert {s.words for s in Status} | {u.words for u in Ungraded} >= {"grader error", "missing files",
                                                                       "unusable folder", "not graded"}


def test_the_student_view_is_a_function_not_a_field():
    import dataclasses

    from grader.result import AssignmentResult, student_view

    assert not {f.name for f in dataclasses.fields(AssignmentResult)} & {"score_override", "max_score_override"}
    original = rich_result()
    view = student_view(original)
    for a, v in zip(original.assignments, view.assignments):
        visible = [s for s in a.scenes if not s.hidden]
        assert v.score == round(sum(s.points or 0 for s in visible), 6)  # the sum of its scenes' points
        assert v.max_score == sum(s.max_points for s in visible)
        assert v.hidden_scenes == (len(a.scenes) - len(visible) or None)  # only where some are hidden
    assert original.assignments[0].max_score == 11.0  # the original is untouched
